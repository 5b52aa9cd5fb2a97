"""A Unified Planning compiler engine: a UP problem and a SPEC in, the attacked problem and a map back out.

So a UP user attacks any problem UP can write as PDDL and solves the result with any UP planner:

    from unified_planning.shortcuts import Compiler, OneshotPlanner
    from adversarial_translate.export import up_compiler

    up_compiler.register()  # the engine "adversary" in UP's factory
    with Compiler(name="adversary", params={"spec": "k=2,method=exact"}) as adversary:
        attacked = adversary.compile(problem)
    with OneshotPlanner(name="fast-downward") as planner:
        plan = planner.solve(attacked.problem).plan
    plan_of_problem = plan.replace_action_instances(attacked.map_back_action_instance)
    report = up_compiler.report_of(attacked)  # the keys of adversary.json

(UP 1.3.0's CompilerResult leaves `plan_back_conversion` None: map back with
`map_back_action_instance`, as above.)

How: the problem is written as PDDL by UP's PDDLWriter (in a temporary directory), translated once by
FD's translator and attacked in memory, as `--adversary SPEC` attacks those files. The attacked
problem is a copy in which each action with removed groundings gets a fresh fluent
`blocked_<action>` over its parameters, true in the initial state for each removed grounding, and
its negation as a precondition (with the SPEC key `pddl=positive`, for planners without negative
preconditions, a fluent `allowed_<action>` instead, true for every grounding FD kept, as a positive
precondition); the static facts the adversary deleted (unit=fact, facts in a units
file) are false in the initial state (their operators are blocked too, so the attacked problem never
allows more than the attacked SAS task); a Stackelberg task loses its leader actions (fix_*), as
--adversary-pddl's files do. Names go back through the writer's `get_item_named`, since PDDLWriter
may rename. An action instance of the attacked problem maps back to the same action of the original
problem with the same parameters.

Compilation kind: none of UP's CompilationKind values means "remove what an adversary chose", and
claiming one would let UP's factory pick this engine when a user asks for, say, a grounder. The
engine has a kind of its own, `AdversaryCompilationKind.ADVERSARY_ATTACK`, its default: ask for the
engine by name, as above, never by a compilation kind.
"""

from __future__ import annotations

import json
import tempfile
from collections import OrderedDict
from enum import Enum, auto
from functools import partial
from pathlib import Path
from typing import Any, Sequence

from unified_planning.engines import CompilerResult, Engine
from unified_planning.engines.compilers.utils import get_fresh_name, replace_action
from unified_planning.engines.mixins.compiler import CompilerMixin
from unified_planning.engines.results import LogLevel, LogMessage
from unified_planning.environment import Environment, get_environment
from unified_planning.exceptions import UPException, UPUnsupportedProblemTypeError, UPUsageError
from unified_planning.io import PDDLWriter
from unified_planning.model import Fluent, InstantaneousAction, Object, Problem, ProblemKind
from unified_planning.model.metrics import MinimizeActionCosts
from unified_planning.model.problem_kind_versioning import LATEST_PROBLEM_KIND_VERSION

from ..adversary import attack
from ..adversary.core.attack_report import log_lines, report_text
from ..adversary.core.budget import Budget
from ..adversary.core.domain import domain_info
from ..errors import AdversaryError, SpecError, TranslateError, UnsupportedTask, UsageError
from ..translation import translate
from . import pddl_text
from .attacked_pddl import AttackedTask, attacked_task, check_exact

ENGINE_NAME = "adversary"
REPORT_METRIC = "adversary_report"  # CompilerResult.metrics key of the report's JSON text

# What PDDLWriter writes and FD's translator reads: classical STRIPS/ADL with action costs.
_SUPPORTED = {
    "problem_class": ["ACTION_BASED"],
    "typing": ["FLAT_TYPING", "HIERARCHICAL_TYPING"],
    "conditions_kind": ["NEGATIVE_CONDITIONS", "DISJUNCTIVE_CONDITIONS", "EXISTENTIAL_CONDITIONS",
                        "UNIVERSAL_CONDITIONS", "EQUALITIES"],
    "effects_kind": ["CONDITIONAL_EFFECTS", "FORALL_EFFECTS", "STATIC_FLUENTS_IN_BOOLEAN_ASSIGNMENTS",
                     "FLUENTS_IN_BOOLEAN_ASSIGNMENTS"],
    "quality_metrics": ["ACTIONS_COST", "PLAN_LENGTH"],
    "actions_cost_kind": ["STATIC_FLUENTS_IN_ACTIONS_COST", "INT_NUMBERS_IN_ACTIONS_COST"],
}


class AdversaryCompilationKind(Enum):
    """This engine's own compilation kind (the module docstring says why it is not one of UP's)."""

    ADVERSARY_ATTACK = auto()


def register(env: Environment | None = None) -> None:
    """Add the engine to UP's factory (of `env`, default UP's global environment) as "adversary";
    registering twice is harmless. Then `Compiler(name="adversary", params={"spec": SPEC})`."""
    factory = (env or get_environment()).factory
    if ENGINE_NAME not in factory.engines:
        factory.add_engine(ENGINE_NAME, __name__, AdversaryCompiler.__name__)


def report_of(result: CompilerResult) -> dict[str, Any]:
    """The attack report of a compilation, as in adversary.json (removed, optimum, units, ...)."""
    return json.loads((result.metrics or {})[REPORT_METRIC])


def _one_line(error: BaseException) -> str:
    return " ".join(str(error).split()) or type(error).__name__


def _up_error(error: AdversaryError) -> UPException:
    """Our error as the UP exception a UP user catches: a bad SPEC or option is a usage error, a
    problem FD cannot translate or a method cannot handle is an unsupported problem."""
    message = f"adversary: {_one_line(error)}"
    if isinstance(error, UsageError):
        return UPUsageError(message)
    if isinstance(error, (TranslateError, UnsupportedTask)):
        return UPUnsupportedProblemTypeError(message)
    return UPException(message)


class AdversaryCompiler(Engine, CompilerMixin):
    """Removes what an adversary with the given SPEC chooses (grounded operators, or static facts with
    unit=fact): `Compiler(name="adversary", params={"spec": "k=1,method=exact"})`; `pddl=positive` in
    the SPEC for planners without negative preconditions. A bad SPEC fails at once, when the engine
    is made, with a one-line UPUsageError."""

    def __init__(self, spec: str | None = None) -> None:
        Engine.__init__(self)
        CompilerMixin.__init__(self, AdversaryCompilationKind.ADVERSARY_ATTACK)
        if not isinstance(spec, str):
            raise UPUsageError('adversary: the SPEC is a string parameter, e.g. '
                               'Compiler(name="adversary", params={"spec": "k=1"})')
        try:
            self._spec = attack.parse(spec)
        except SpecError as error:
            raise UPUsageError(f"adversary: bad spec {spec!r}: {_one_line(error)}") from None

    @property
    def name(self) -> str:
        return ENGINE_NAME

    @staticmethod
    def supported_kind() -> ProblemKind:
        kind = ProblemKind(version=LATEST_PROBLEM_KIND_VERSION)
        for feature, values in _SUPPORTED.items():
            for value in values:
                getattr(kind, f"set_{feature}")(value)
        return kind

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return problem_kind <= AdversaryCompiler.supported_kind()

    @staticmethod
    def supports_compilation(compilation_kind: Any) -> bool:
        return compilation_kind == AdversaryCompilationKind.ADVERSARY_ATTACK

    @staticmethod
    def resulting_problem_kind(problem_kind: ProblemKind, compilation_kind: Any = None) -> ProblemKind:
        """The blocked groundings are negative preconditions (positive ones with pddl=positive, which
        this static method cannot see)."""
        kind = problem_kind.clone()
        kind.set_conditions_kind("NEGATIVE_CONDITIONS")
        return kind

    def _compile(self, problem: Any, compilation_kind: Any) -> CompilerResult:
        if not self.supports_compilation(compilation_kind):
            raise UPUsageError(f"adversary: the engine compiles only its own kind "
                               f"{AdversaryCompilationKind.ADVERSARY_ATTACK.name}, not {compilation_kind}")
        if not isinstance(problem, Problem):
            raise UPUnsupportedProblemTypeError(f"adversary: attacks a Problem, "
                                                f"not a {type(problem).__name__}")
        writer = PDDLWriter(problem)
        logged: list[str] = []
        try:
            report, kept = self._attack(writer, logged)
            task = attacked_task(report, kept)
            check_exact(task)  # a grounding split by FD (a disjunctive precondition) and removed in part
        except AdversaryError as error:
            raise _up_error(error) from None
        attacked = attacked_problem(problem, writer, task, self._spec.get("pddl") == "positive")
        back = {action: problem.action(action.name) for action in attacked.actions}
        messages = [LogMessage(LogLevel.INFO, line) for line in logged + log_lines(report)]
        return CompilerResult(attacked, partial(replace_action, map=back), self.name,
                              log_messages=messages, metrics={REPORT_METRIC: report_text(report)})

    def _attack(self, writer: PDDLWriter, log: list[str]) -> tuple[dict[str, Any], list[str]]:
        """The problem as PDDL files, translated once and attacked: the report and the operators kept."""
        with tempfile.TemporaryDirectory(prefix="adversary-up-") as folder:
            domain, problem = Path(folder, "domain.pddl"), Path(folder, "problem.pddl")
            writer.write_domain(str(domain))
            writer.write_problem(str(problem))
            task = translate(domain, problem)
            report = attack.attack(task, self._spec, Budget(self._spec.time_limit), log=log.append,
                                   domain=domain_info(domain), pddl=(domain, problem))
            return report, [operator.name for operator in task.operators]


def _named(writer: PDDLWriter, pddl_name: str) -> tuple[Any, list[Object]]:
    """The UP item and objects of a PDDL grounding such as "(drive t1 a b)" or "(road a b)"."""
    head, *args = pddl_text.atom(pddl_name)
    return writer.get_item_named(head), [writer.get_item_named(arg) for arg in args]


def _by_action(writer: PDDLWriter, names: Sequence[str]) -> dict[str, list[list[Object]]]:
    """Operator names such as "(drive t1 a b)" grouped by the UP action they ground."""
    grouped: dict[str, list[list[Object]]] = {}
    for name in names:
        action, args = _named(writer, name)
        grouped.setdefault(action.name, []).append(args)
    return grouped


def attacked_problem(problem: Problem, writer: PDDLWriter, task: AttackedTask,
                     positive: bool = False) -> Problem:
    """A copy of `problem` without the removed groundings, deleted static facts and leader actions of
    `task`, in the names of the PDDL that `writer` wrote; `positive`: allowed_ fluents, true for
    the groundings kept (FD's reachable ones: the others never apply anyway), no negative precondition."""
    attacked = problem.clone()
    attacked.name = f"{ENGINE_NAME}_{problem.name}"
    if task.drop_prefix:
        followers = [action for action in attacked.actions
                     if not writer.get_pddl_name(problem.action(action.name)).startswith(task.drop_prefix)]
        attacked.clear_actions()
        attacked.add_actions(followers)
    removed = _by_action(writer, task.removed_operators)
    kept = _by_action(writer, task.kept_operators) if positive else {}
    for action_name, groundings in removed.items():
        true_for = kept.get(action_name, []) if positive else groundings
        _guard(attacked, attacked.action(action_name), true_for, positive)
    for fact in task.removed_facts:
        fluent, args = _named(writer, fact)
        attacked.set_initial_value(fluent(*args), False)
    _rekey_action_costs(attacked)
    return attacked


def _guard(problem: Problem, action: InstantaneousAction, true_for: list[list[Object]],
           positive: bool) -> None:
    """A fresh fluent over the action's parameters, true exactly for `true_for`, that the action now
    requires false (blocked_, true for the removed groundings) or, `positive`, true (allowed_, true
    for the kept ones)."""
    env = problem.environment
    signature = OrderedDict((parameter.name, parameter.type) for parameter in action.parameters)
    fluent = Fluent(get_fresh_name(problem, f"{'allowed' if positive else 'blocked'}_{action.name}"),
                    env.type_manager.BoolType(), signature, env)
    problem.add_fluent(fluent, default_initial_value=False)
    for args in true_for:
        problem.set_initial_value(fluent(*args), True)
    condition = fluent(*action.parameters)
    action.add_precondition(condition if positive else env.expression_manager.Not(condition))


def _rekey_action_costs(problem: Problem) -> None:
    """UP keys action costs by action, hashed by content: once a precondition changed, the costs
    must be keyed by the changed actions (dropped ones go), or a planner would read the default cost."""
    metrics = list(problem.quality_metrics)
    problem.clear_quality_metrics()
    for metric in metrics:
        if isinstance(metric, MinimizeActionCosts):
            costs = {problem.action(action.name): cost for action, cost in metric.costs.items()
                     if problem.has_action(action.name)}
            metric = MinimizeActionCosts(costs, default=metric.default, environment=problem.environment)
        problem.add_quality_metric(metric)
