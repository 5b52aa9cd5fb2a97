"""Random removal units within the budget: the draw `random` and `random-plan` share under a threat model.

Units are taken in a seeded random order while they fit the budget left. With keep=solvable a unit is
passed over (a redraw) when its removal, with those drawn before, cuts the goal off in the delete
relaxation, or when the witness planner (witness.py) then finds no plan; a plan it found that avoids a
later unit shows that unit harmless without a call. The last plan found is the report's witness.
"""

from __future__ import annotations

from typing import Iterable

from ..core.method import AttackContext, AttackResult, removals_of_units
from ..witness import relaxed_check, stays_solvable


def draw(context: AttackContext, candidates: Iterable[int], reason: str) -> AttackResult:
    model = context.model
    order = sorted(set(candidates))
    context.rng.shuffle(order)
    relaxed = relaxed_check(context) if model.keep_solvable else None
    result = AttackResult()
    chosen: list[int] = []
    spent, passed_over = 0, 0
    for unit in order:
        if spent + model.costs[unit] > model.budget:
            continue
        if model.keep_solvable and not stays_solvable(context, relaxed, result.plans,
                                                      model.operators_of([*chosen, unit])):
            passed_over += 1
            continue
        chosen.append(unit)
        spent += model.costs[unit]
    result.removals, result.units = removals_of_units(context, chosen, reason), chosen
    if passed_over:
        result.notes.append(f"keep=solvable: passed over {passed_over} drawn unit(s) that left no plan")
    if spent < model.budget:
        result.notes.append(f"spent {spent} of the budget {model.budget}: no further unit fits")
    return result
