"""Removing a smallest relaxed landmark of at most k operators: a certified unsolvability attack.

Every relaxed plan uses an operator of the set, so once it is removed the goal is unreachable in
the delete relaxation (h^max infinite), hence in the task. Shared by `method=landmark` and the
window method's first step (its certified cut).
"""

from __future__ import annotations

import time
from typing import Callable

from ..core.method import AttackContext, AttackResult, removals_of_units
from .landmarks import RelaxedLandmarks
from .reachability import RelaxedTask, certificate, goal_holds_initially, unsupported_features


def remove_landmark(context: AttackContext, result: AttackResult, expired: Callable[[], bool],
                    reason: str) -> tuple[bool, bool]:
    """Look for a smallest relaxed landmark of size <= k; if found, remove it into `result`.

    Returns (found, proved): proved means the answer (also "none exists") is definitive."""
    if goal_holds_initially(context.task):  # the empty plan needs no operator: nothing is a landmark
        result.extra["relaxed_plans"] = 0
        return False, True
    model = context.model
    landmarks = RelaxedLandmarks(RelaxedTask(context.task), None if model.is_plain else model)
    landmark, proved = landmarks.smallest(context.k, expired)
    result.extra["relaxed_plans"] = len(landmarks.plans)
    if landmark is None:
        return False, proved
    result.units = sorted(landmark)
    result.removals += removals_of_units(context, result.units, reason, makes_unsolvable=True)
    for removal in result.removals:
        context.log(f"Adversary landmark operator: {removal.name}")
    result.attacked_unsolvable = True
    result.extra["certificate"] = certificate(context.task, model.operators_of(result.units))
    return True, True


def certified_cut(context: AttackContext, result: AttackResult) -> bool:
    """The window method's first step: a relaxed landmark of size <= k found within `cut-time`.

    No table, no search, and the attacked task is provably unsolvable. Tasks with conditional
    effects or axioms are left to the window search."""
    if unsupported_features(context.task) or context.model.keep_solvable:
        return False
    deadline = time.monotonic() + context.spec.options.get("cut-time", 1.0)
    found, proved = remove_landmark(context, result, lambda: context.budget.expired() or time.monotonic() > deadline,
                                    "relaxed landmark (certified cut)")
    if not found:
        result.notes.append(f"no relaxed landmark of size <= {context.k}"
                            + ("" if proved else " found within cut-time") + "; window search")
    return found
