"""What the exact methods share: the supported-input check and their optimal oracle."""

from __future__ import annotations

from typing import Callable

from fast_downward.translate.sas_tasks import SASTask

from ..oracle import planner_config
from ..relaxed.interdiction import InterdictionSolver, Outcome
from ..oracle.fd_search import Oracle
from ..relaxed.reachability import unsupported_features
from ..core.spec import Key, SpecError, text_value
from ..core.method import AttackContext

EXACT_KEYS = (
    Key("planner", text_value, "astar(lmcut())", "an optimal FD search (A* with an admissible heuristic)"),
)


class UnsupportedTask(ValueError):
    """The task has a feature a method cannot handle soundly (FD's 'unsupported' exit code 34)."""


def require_supported(task: SASTask, method: str) -> None:
    features = unsupported_features(task)
    if features:
        raise UnsupportedTask(f"method {method} does not support {' and '.join(features)}")


def optimal_oracle(context: AttackContext) -> Oracle:
    text = context.spec.options.get("planner") or "astar(lmcut())"
    try:
        config = planner_config.from_text(text)
    except ValueError as error:
        raise SpecError(str(error)) from None
    if not config.optimal:
        raise SpecError(f"planner {text!r} is not an optimal search; exact methods need astar(...)")
    return Oracle(context.task, config, context.budget, jobs=1)


def solve(context: AttackContext, method: str,
          question: Callable[[InterdictionSolver], Outcome]) -> tuple[InterdictionSolver, Outcome]:
    """Check the input, set up the optimal oracle, and answer one interdiction question.

    The solver gets the context's log for its progress lines on long questions."""
    require_supported(context.task, method)
    oracle = optimal_oracle(context)
    try:
        solver = InterdictionSolver(oracle, log=context.log)
        return solver, question(solver)
    finally:
        oracle.close()
