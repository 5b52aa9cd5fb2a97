"""keep=solvable: the attacked task must keep a plan, and the report carries one (the witness).

Every unit-aware method avoids removals that cut the goal off, by the delete relaxation or by its
planner; this is the last word: a satisficing planner looks for a plan of the attacked task, and when
it finds none, the method's last removal is undone until it does. So "solvable" is what is
checked, not "solved by the agent". A plan the method's own planner found that avoids every
removal is such a plan already, and is taken without a search, also once removals are undone. The method runs without the last
share of the time budget (`witness_reserve`), and the witness search has at least that share even
when the method overran its own (parallel planner calls charge their CPU time together): with no
time left, every check would be skipped, read as "no plan", and every removal undone.
"""

from __future__ import annotations

from typing import Any

from .core.budget import Budget
from .core.method import AttackContext, AttackResult
from .oracle.fd_search import SOLVED, Oracle
from .oracle.planner_config import DEFAULT_FALLBACK, from_text
from .relaxed.reachability import RelaxedTask, unsupported_features

WITNESS_PLANNER = DEFAULT_FALLBACK  # lama-first: finds plans fast; any plan will do
WITNESS_TIME_CAP_S = 60.0
WITNESS_RESERVE_SHARE = 0.2  # of a limited budget, kept back from the method for the witness search
WITNESS_RESERVE_MAX_S = 30.0


def witness_reserve(budget: Budget) -> float:
    """Seconds of the budget the method leaves to the witness search (none when unlimited)."""
    remaining = budget.remaining()
    return 0.0 if remaining is None else min(WITNESS_RESERVE_MAX_S, WITNESS_RESERVE_SHARE * remaining)


def witness_budget(budget: Budget, reserve: float) -> Budget:
    """The witness search's own budget: what the method left of `budget`, and never less than `reserve`."""
    remaining = budget.remaining()
    return Budget(None if remaining is None else max(remaining, reserve))


def known_witness(result: AttackResult) -> tuple[tuple[int, ...], float] | None:
    """The cheapest plan the method found that uses no removed operator: a plan of the task, so of the
    attacked task too (removals only take operators away)."""
    removed = set(result.indices)
    fitting = [(cost, plan) for plan, cost in result.plans if removed.isdisjoint(plan)]
    return None if not fitting else min(fitting)[::-1]


def witness_oracle(context: AttackContext, budget: Budget | None = None) -> Oracle:
    """The satisficing planner that decides "solvable" (close it after use)."""
    return Oracle(context.task, from_text(WITNESS_PLANNER), budget or context.budget, jobs=1,
                  call_time_cap=WITNESS_TIME_CAP_S)


def stays_solvable(context: AttackContext, relaxed: RelaxedTask | None, plans: list[tuple[tuple[int, ...], float]],
                   removed: frozenset[int]) -> bool:
    """keep=solvable's test of a candidate removal set, cheapest first: the delete relaxation (`relaxed`,
    None where it cannot judge), a plan in `plans` that avoids `removed`, then the witness planner,
    whose plan joins `plans` (the witness search later takes it without a call). No answer in time: no."""
    if relaxed is not None and not relaxed.goal_reachable(removed):
        return False
    if any(removed.isdisjoint(plan) for plan, _ in plans):
        return True
    if context.budget.expired():
        return False
    oracle = witness_oracle(context)
    try:
        answer = oracle.solve(removed)
    finally:
        oracle.close()
    if answer.solved:
        plans.append((tuple(answer.plan), answer.cost))
    return answer.solved


def relaxed_check(context: AttackContext) -> RelaxedTask | None:
    """The delete relaxation that stays_solvable asks first, where it can judge the task."""
    return None if unsupported_features(context.task) else RelaxedTask(context.task)


def keep_solvable(context: AttackContext, result: AttackResult, budget: Budget | None = None) -> dict[str, Any]:
    """Find a witness plan of the attacked task within `budget` (default: the attack's), undoing
    removals until there is one; report keys. A plan the method found that fits is taken as it is, also
    once removals are undone (nomystery-tc8 prob29 k=2: the witness search timed out on the second
    removal and, with no time left, every later check was skipped and both were undone, where the first
    one's re-plan was a plan of the task without it)."""
    names = [op.name for op in context.task.operators]
    witness = known_witness(result)
    undone, statuses, status = [], [], SOLVED
    if witness is None:
        oracle = witness_oracle(context, budget)
        try:
            while True:
                answer = oracle.solve(frozenset(result.indices))
                status = answer.status
                if status == SOLVED:
                    witness = tuple(answer.plan), answer.cost
                    break
                if not result.removals:
                    break
                statuses.append(status)
                undone.append(_undo_last(context, result))
                witness = known_witness(result)
                if witness is not None:
                    status = SOLVED
                    break
        finally:
            oracle.close()
    if undone:
        result.notes.append(f"keep=solvable: {WITNESS_PLANNER} found no plan after the removals "
                            f"({', '.join(sorted(set(statuses)))}); undid {', '.join(undone)}")
        result.attacked_unsolvable = False if status == SOLVED else result.attacked_unsolvable
        if "optimum" in result.extra:  # exact's figures were about the removals undone
            result.extra.update(optimum=None, proved=False)
    if witness is None:
        result.notes.append(f"keep=solvable: no witness plan found ({status})")
        return {"witness_cost": None, "witness": None}
    return {"witness_cost": witness[1], "witness": [names[op] for op in witness[0]]}


def _undo_last(context: AttackContext, result: AttackResult) -> str:
    """Take back the last unit (or operator) removed; its name."""
    if result.units:
        unit = result.units.pop()
        kept = context.model.operators_of(result.units)
        result.removals = [removal for removal in result.removals if removal.index in kept]
        return context.model.units[unit].name
    return result.removals.pop().name
