"""The base of methods that work from the adversary's own plans (random-plan, bruteforce)."""

from __future__ import annotations

from ..core.method import AttackContext, AttackResult, Method
from ..oracle.session import PLANNING_KEYS, PlanningSession


class PlanningMethod(Method):
    """A method that works from the adversary's own plans: it gets a session, the report its figures."""

    keys = PLANNING_KEYS

    def attack(self, context: AttackContext) -> AttackResult:
        session = PlanningSession.for_attack(context)
        try:
            result = self.attack_with(context, session)
            result.extra.update(session.report())
            return result
        finally:
            session.close()

    def attack_with(self, context: AttackContext, session: PlanningSession) -> AttackResult:
        raise NotImplementedError
