"""Random removal units within the budget: the draw `random` and `random-plan` share under a threat model.

Units are taken in a seeded random order while they fit the budget left; with keep=solvable a unit
whose removal (with those drawn before) cuts the goal off in the delete relaxation is passed over
(a redraw), and the witness check (witness.py) has the last word.
"""

from __future__ import annotations

from typing import Iterable

from ..core.method import AttackContext, AttackResult, removals_of_units
from ..relaxed.reachability import RelaxedTask, unsupported_features


def draw(context: AttackContext, candidates: Iterable[int], reason: str) -> AttackResult:
    model = context.model
    order = sorted(set(candidates))
    context.rng.shuffle(order)
    relaxed = RelaxedTask(context.task) if model.keep_solvable and not unsupported_features(context.task) else None
    chosen: list[int] = []
    spent = 0
    for unit in order:
        if spent + model.costs[unit] > model.budget:
            continue
        if relaxed is not None and not relaxed.goal_reachable(model.operators_of([*chosen, unit])):
            continue
        chosen.append(unit)
        spent += model.costs[unit]
    result = AttackResult(removals=removals_of_units(context, chosen, reason), units=chosen)
    if spent < model.budget:
        result.notes.append(f"spent {spent} of the budget {model.budget}: no further unit fits")
    return result
