"""Random removal units within the budget: the draw `random` and `random-plan` share under a threat model.

Units are taken in a seeded random order while they fit the budget left. With keep=solvable a unit is
passed over (a redraw) when its removal, with those drawn before, cuts the goal off in the delete
relaxation, or when the witness planner (witness.py) then finds no plan; a plan it found that avoids a
later unit shows that unit harmless without a call. The last plan found is the report's witness.
"""

from __future__ import annotations

from typing import Iterable

from ..core.method import AttackContext, AttackResult, removals_of_units
from ..oracle.fd_search import Oracle
from ..relaxed.reachability import RelaxedTask, unsupported_features
from ..witness import witness_oracle


def draw(context: AttackContext, candidates: Iterable[int], reason: str) -> AttackResult:
    model = context.model
    order = sorted(set(candidates))
    context.rng.shuffle(order)
    relaxed = RelaxedTask(context.task) if model.keep_solvable and not unsupported_features(context.task) else None
    oracle = witness_oracle(context) if model.keep_solvable else None
    result = AttackResult()
    chosen: list[int] = []
    spent, passed_over = 0, 0
    try:
        for unit in order:
            if spent + model.costs[unit] > model.budget:
                continue
            if oracle is not None and not _stays_solvable(context, relaxed, oracle, result, [*chosen, unit]):
                passed_over += 1
                continue
            chosen.append(unit)
            spent += model.costs[unit]
    finally:
        if oracle is not None:
            oracle.close()
    result.removals, result.units = removals_of_units(context, chosen, reason), chosen
    if passed_over:
        result.notes.append(f"keep=solvable: passed over {passed_over} drawn unit(s) that left no plan")
    if spent < model.budget:
        result.notes.append(f"spent {spent} of the budget {model.budget}: no further unit fits")
    return result


def _stays_solvable(context: AttackContext, relaxed: RelaxedTask | None, oracle: Oracle,
                    result: AttackResult, units: list[int]) -> bool:
    """Whether the task without `units` keeps a plan: the relaxation first, then a plan already found
    that avoids them, then the witness planner (its plan is kept in `result`). No answer in time: no."""
    removed = context.model.operators_of(units)
    if relaxed is not None and not relaxed.goal_reachable(removed):
        return False
    if any(removed.isdisjoint(plan) for plan, _ in result.plans):
        return True
    if context.budget.expired():
        return False
    answer = oracle.solve(frozenset(removed))
    result.remember(answer)
    return answer.solved
