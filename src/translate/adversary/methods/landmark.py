"""`landmark`: a disjunctive action landmark of at most k operators, removed: provably unsolvable.

Every relaxed plan must use an operator of the removed set, so after removal the goal is
unreachable in the delete relaxation (h^max infinite), hence in the task. The set is found by
an implicit hitting-set loop over relaxed plans, by increasing size, so it is a smallest one
(among relaxed-plan landmarks).
"""

from __future__ import annotations

from ...errors import SpecError
from ..core.method import AttackContext, AttackResult, Method
from ..relaxed.cut import remove_landmark
from ..relaxed.reachability import require_supported
from .fill import FILL_KEY, complete


class LandmarkMethod(Method):
    name = "landmark"
    summary = "remove a disjunctive action landmark of size <= k (certified unsolvable)"
    keys = (FILL_KEY,)
    units = True

    def attack(self, context: AttackContext) -> AttackResult:
        if context.model.keep_solvable:
            raise SpecError("method landmark removes a landmark, which leaves no plan: keep=solvable forbids it")
        require_supported(context.task, f"method {self.name}")
        result = AttackResult()
        found, proved = remove_landmark(context, result, context.budget.expired, "landmark operator")
        if not found:
            result.timed_out = not proved
            result.notes.append(f"no disjunctive action landmark of size <= {context.k} "
                                f"in the delete relaxation" + (" (time budget ran out)" if result.timed_out else ""))
            result.extra.update(unsolvable=False, proved=proved, optimum=None, certificate=None)
            return complete(context, result)
        result.extra.update(unsolvable=True, proved=True, optimum=None)
        return result
