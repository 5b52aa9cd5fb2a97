"""`landmark`: a disjunctive action landmark of at most k operators, removed: provably unsolvable.

Every relaxed plan must use an operator of the removed set, so after removal the goal is
unreachable in the delete relaxation (h^max infinite), hence in the task. The set is found by
an implicit hitting-set loop over relaxed plans, by increasing size, so it is a smallest one
(among relaxed-plan landmarks).
"""

from __future__ import annotations

import time

from ..relaxed import RelaxedTask, certificate, unsupported_features
from ..relaxed_landmarks import RelaxedLandmarks
from .base import AttackContext, AttackResult, Method, Removal
from .exact_support import require_supported
from .fill import FILL_KEY, complete


def certified_cut(context: AttackContext, result: AttackResult) -> bool:
    """Remove a smallest relaxed landmark of size <= k if one is found within `cut-time`; say so.

    The window method's first step: no table, no search, and the attacked task is provably
    unsolvable. Tasks with conditional effects or axioms are left to the window search."""
    if unsupported_features(context.task):
        return False
    deadline = time.monotonic() + context.spec.options.get("cut-time", 1.0)
    landmarks = RelaxedLandmarks(RelaxedTask(context.task))
    landmark, proved = landmarks.smallest(
        context.k, lambda: context.budget.expired() or time.monotonic() > deadline)
    result.extra["relaxed_plans"] = len(landmarks.plans)
    if landmark is None:
        result.notes.append(f"no relaxed landmark of size <= {context.k}"
                            + ("" if proved else " found within cut-time") + "; window search")
        return False
    for index in sorted(landmark):
        result.removals.append(Removal(index, context.task.operators[index].name, makes_unsolvable=True,
                                       reason="relaxed landmark (certified cut)"))
        context.log(f"Adversary certified cut: {context.task.operators[index].name}")
    result.attacked_unsolvable = True
    result.extra["certificate"] = certificate(context.task, landmark)
    return True


class LandmarkMethod(Method):
    name = "landmark"
    summary = "remove a disjunctive action landmark of size <= k (certified unsolvable)"
    keys = (FILL_KEY,)

    def attack(self, context: AttackContext) -> AttackResult:
        require_supported(context.task, self.name)
        landmarks = RelaxedLandmarks(RelaxedTask(context.task))
        landmark, _ = landmarks.smallest(context.k, context.budget.expired)
        result = AttackResult()
        result.extra["relaxed_plans"] = len(landmarks.plans)
        if landmark is None:
            result.timed_out = context.budget.exhausted
            result.notes.append(f"no disjunctive action landmark of size <= {context.k} "
                                f"in the delete relaxation" + (" (time budget ran out)" if result.timed_out else ""))
            result.extra.update(unsolvable=False, proved=not result.timed_out, optimum=None, certificate=None)
            return complete(context, result)
        for index in sorted(landmark):
            result.removals.append(Removal(index, context.task.operators[index].name,
                                           makes_unsolvable=True, reason="landmark operator"))
        result.attacked_unsolvable = True
        result.extra.update(unsolvable=True, proved=True, optimum=None,
                            certificate=certificate(context.task, landmark))
        return result
