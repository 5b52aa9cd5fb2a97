"""`landmark`: a disjunctive action landmark of at most k operators, removed: provably unsolvable.

Every relaxed plan must use an operator of the removed set, so after removal the goal is
unreachable in the delete relaxation (h^max infinite), hence in the task. The set is found by
an implicit hitting-set loop over relaxed plans, by increasing size, so it is a smallest one
(among relaxed-plan landmarks).
"""

from __future__ import annotations

from ..hitting_sets import find_hitting_set
from ..relaxed import RelaxedTask, certificate
from .base import AttackContext, AttackResult, Method, Removal
from .exact_support import require_supported
from .fill import FILL_KEY, complete


def smallest_relaxed_landmark(relaxed: RelaxedTask, limit: int, expired) -> tuple[frozenset[int] | None, int]:
    """A smallest operator set (size <= limit) cutting the goal off in the relaxation, and #relaxed plans."""
    plans: list[frozenset[int]] = []
    for size in range(limit + 1):
        while not expired():
            candidate = find_hitting_set(plans, size)
            if candidate is None:
                break
            plan = relaxed.relaxed_plan(candidate)
            if plan is None:
                return candidate, len(plans)
            plans.append(plan)
    return None, len(plans)


class LandmarkMethod(Method):
    name = "landmark"
    summary = "remove a disjunctive action landmark of size <= k (certified unsolvable)"
    keys = (FILL_KEY,)

    def attack(self, context: AttackContext) -> AttackResult:
        require_supported(context.task, self.name)
        relaxed = RelaxedTask(context.task)
        landmark, plans = smallest_relaxed_landmark(relaxed, context.k, context.budget.expired)
        result = AttackResult()
        result.extra["relaxed_plans"] = plans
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
