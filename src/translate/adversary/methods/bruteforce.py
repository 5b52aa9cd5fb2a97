"""`bruteforce`: the paper's baseline, applied greedily k times.

Plan; re-plan without each operator of that plan (in parallel); remove the most damaging one
(unsolvable counts as infinitely damaging); repeat on the attacked task. The scan skips
candidates only where that provably cannot change the choice (see most_damaging).
A long scan reports its figures in a progress line every few seconds (core/progress_log.py).
"""

from __future__ import annotations

from ..core.progress_log import ProgressLog
from ..relaxed.most_damaging import Scan, most_damaging
from ..oracle.session import PlanningSession
from .planning_method import PlanningMethod
from ..relaxed.reachability import RelaxedTask, unsupported_features
from ..core.method import AttackContext, AttackResult, Removal
from .bruteforce_units import greedy_units


class BruteforceMethod(PlanningMethod):
    name = "bruteforce"
    summary = "re-plan without each plan operator, remove the most damaging; greedy for k > 1"
    units = True

    def figures_without_plans(self) -> dict:
        """The scan's counts, all 0 (summed over the greedy steps as they come)."""
        return {"candidates": dict.fromkeys(("planner_calls", "skipped_by_relaxation", "skipped_by_bound", "unknown"), 0)}

    def attack_with(self, context: AttackContext, session: PlanningSession) -> AttackResult:
        if not context.model.is_plain:
            return greedy_units(context, session)
        progress = ProgressLog(context.log)  # elapsed time counted from the attack's start
        result = AttackResult()
        removed: frozenset[int] = frozenset()
        base = session.plan()
        result.base_cost = base.cost
        relaxed = None if unsupported_features(context.task) else RelaxedTask(context.task)
        totals = self.figures_without_plans()["candidates"]

        def report(scan: Scan) -> None:
            progress.maybe(lambda: (
                f"bruteforce k={context.k}: removal {len(result.removals) + 1} of {context.k}, "
                f"{scan.scanned}/{scan.candidates} plan operators scanned, "
                f"{totals['planner_calls'] + scan.planner_calls} planner calls, "
                f"most damaging so far {scan.best_text()} (plan cost {base.cost:g})"))

        for _ in range(context.k):
            if base.unsolvable:
                result.attacked_unsolvable = True
                if not result.removals:
                    result.notes.append("the adversary's planner proved the task unsolvable; nothing to remove")
                break
            if not base.solved:
                result.notes.append(f"the adversary's planner found no plan ({base.status})")
                break
            if not base.plan:
                result.notes.append("the adversary's plan is empty (the goal holds initially); nothing to remove")
                break
            scan = most_damaging(base.plan, removed, base, session.plan_many, session.oracle.jobs,
                                 relaxed=relaxed, optimal=session.oracle.planner.optimal, on_batch=report)
            for key in totals:
                totals[key] += getattr(scan, key)
            if scan.best is None:
                result.notes.append("no re-planning call finished within the budget")
                break
            best, best_result = scan.best, scan.result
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
        if totals["unknown"]:
            result.notes.append(f"{totals['unknown']} re-planning calls gave no answer (time or memory)")
        result.extra["candidates"] = totals
        if len(result.removals) < context.k and result.attacked_unsolvable is not True and base.solved:
            result.notes.append(f"removed {len(result.removals)} of k={context.k}")
        return result
