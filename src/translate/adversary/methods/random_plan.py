"""`random-plan`: k random operators of the adversary's own plan, the stronger control."""

from __future__ import annotations

from ..oracle.session import PlanningSession
from .planning_method import PlanningMethod
from ..core.method import AttackContext, AttackResult, Removal
from .unit_draw import draw


class RandomPlanMethod(PlanningMethod):
    name = "random-plan"
    summary = "k random operators of the adversary's plan"
    units = True

    def attack_with(self, context: AttackContext, session: PlanningSession) -> AttackResult:
        result = AttackResult()
        base = session.plan()
        result.base_cost = base.cost
        if base.unsolvable:
            result.attacked_unsolvable = True
            result.notes.append("the adversary's planner proved the task unsolvable; nothing to remove")
        elif not base.solved:
            result.timed_out = context.budget.expired()
            result.notes.append(f"the adversary's planner found no plan ({base.status})")
        elif not context.model.is_plain:
            drawn = draw(context, context.model.units_meeting(base.plan), "random unit on the plan")
            result.removals, result.units, result.plans = drawn.removals, drawn.units, drawn.plans
            result.notes += drawn.notes
        else:
            operators = list(dict.fromkeys(base.plan))
            chosen = context.rng.sample(operators, min(context.k, len(operators)))
            if context.k > len(operators):
                result.notes.append(f"k={context.k} exceeds the {len(operators)} distinct plan operators")
            result.removals = [Removal(i, context.task.operators[i].name, reason="random plan operator")
                               for i in chosen]
        return result
