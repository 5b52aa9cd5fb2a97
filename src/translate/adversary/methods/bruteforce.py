"""`bruteforce`: the paper's baseline, applied greedily k times.

Plan; re-plan without each operator of that plan (in parallel); remove the most damaging one
(unsolvable counts as infinitely damaging); repeat on the attacked task.
"""

from __future__ import annotations

import math

from ..oracle import PlanResult
from ..planning import PLANNING_KEYS, PlanningSession
from .base import AttackContext, AttackResult, Method, Removal


def damage(base_cost: float, result: PlanResult) -> float | None:
    """Cost increase of a re-plan; inf when unsolvable, None when unknown."""
    if result.unsolvable:
        return math.inf
    if result.solved and result.cost is not None:
        return result.cost - base_cost
    return None


class BruteforceMethod(Method):
    name = "bruteforce"
    summary = "re-plan without each plan operator, remove the most damaging; greedy for k > 1"
    keys = PLANNING_KEYS

    def attack(self, context: AttackContext) -> AttackResult:
        session = PlanningSession(context)
        try:
            result = self._greedy(context, session)
            result.extra.update(session.report())
            return result
        finally:
            session.close()

    def _greedy(self, context: AttackContext, session: PlanningSession) -> AttackResult:
        result = AttackResult()
        removed: frozenset[int] = frozenset()
        base = session.plan()
        result.base_cost = base.cost
        unknown_total = 0
        for _ in range(context.k):
            if base.unsolvable:
                result.attacked_unsolvable = True
                if not result.removals:
                    result.notes.append("the adversary's planner proved the task unsolvable; nothing to remove")
                break
            if not base.solved:
                result.notes.append(f"the adversary's planner found no plan ({base.status})")
                break
            candidates = list(dict.fromkeys(base.plan))
            replans = session.plan_many([removed | {c} for c in candidates])
            scored = [(damage(base.cost, r), position, c, r)
                      for position, (c, r) in enumerate(zip(candidates, replans))]
            known = [entry for entry in scored if entry[0] is not None]
            unknown_total += len(scored) - len(known)
            if not known:
                result.notes.append("no re-planning call finished within the budget")
                break
            _, _, best, best_result = max(known, key=lambda e: (e[0], -e[1]))
            removed = removed | {best}
            result.removals.append(Removal(
                best, context.task.operators[best].name,
                predicted_cost=best_result.cost,
                predicted_damage=None if best_result.unsolvable else best_result.cost - result.base_cost,
                makes_unsolvable=best_result.unsolvable, reason="most damaging plan operator"))
            context.log(f"Adversary bruteforce step {len(result.removals)}: "
                        f"{context.task.operators[best].name} -> "
                        f"{'unsolvable' if best_result.unsolvable else best_result.cost}")
            base = best_result
            if context.budget.expired():
                break
        result.timed_out = context.budget.expired()
        if result.attacked_unsolvable is None and base.status in ("solved", "unsolvable"):
            result.attacked_unsolvable = base.unsolvable
        if unknown_total:
            result.notes.append(f"{unknown_total} re-planning calls gave no answer (time or memory)")
        if len(result.removals) < context.k and result.attacked_unsolvable is not True and base.solved:
            result.notes.append(f"removed {len(result.removals)} of k={context.k}")
        return result
