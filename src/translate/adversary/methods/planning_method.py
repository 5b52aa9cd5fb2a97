"""The base of methods that work from the adversary's own plans (random-plan, bruteforce)."""

from __future__ import annotations

from ..core.method import AttackContext, AttackResult, Method
from ..oracle.session import PLANNING_KEYS, PlanningSession


class PlanningMethod(Method):
    """A method that works from the adversary's own plans: it gets a session, the report its figures."""

    keys = PLANNING_KEYS

    def attack(self, context: AttackContext) -> AttackResult:
        model = context.model
        session = PlanningSession.for_attack(context)
        try:
            if model.affordable(range(len(model.units))):
                result = self.attack_with(context, session)
            else:  # transport's roads cost their length: k=3 buys none, and no plan is needed to say so
                result = AttackResult()
                result.notes.append(f"no unit fits the budget {model.budget}: nothing to remove, no plan needed")
                result.extra.update(self.figures_without_plans())
            result.extra.update(session.report())
            return result
        finally:
            session.close()

    def attack_with(self, context: AttackContext, session: PlanningSession) -> AttackResult:
        raise NotImplementedError

    def figures_without_plans(self) -> dict:
        """The method's own report figures when it made no planner call."""
        return {}
