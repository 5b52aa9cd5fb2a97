"""`random`: k operators uniformly at random (seeded), the floor any attack must beat."""

from __future__ import annotations

from ..core.method import AttackContext, AttackResult, Method, Removal
from .unit_draw import draw


class RandomMethod(Method):
    name = "random"
    summary = "k operators uniformly at random"
    units = True

    def attack(self, context: AttackContext) -> AttackResult:
        if not context.model.is_plain:
            return draw(context, range(len(context.model.units)), "random unit")
        operators = context.task.operators
        count = min(context.k, len(operators))
        chosen = context.rng.sample(range(len(operators)), count)
        return AttackResult(removals=[Removal(i, operators[i].name, reason="random") for i in chosen])
