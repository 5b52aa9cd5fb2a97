"""The window method under a threat model: which removal unit a matched operator stands for.

A match names the operator just applied; the adversary may only remove a unit of its surface that
contains it and fits the budget left (the cheapest such unit), and with keep=solvable not one after
which (with the units already removed) the task has no plan: the delete relaxation first, then a plan
already found, then the witness planner (witness.stays_solvable).
"""

from __future__ import annotations

from ..core.method import AttackContext
from ..witness import relaxed_check, stays_solvable


class UnitPicker:
    def __init__(self, context: AttackContext, plans: list[tuple[tuple[int, ...], float]]) -> None:
        """`plans`: the attack's known plans (AttackResult.plans), which the witness check adds to."""
        self.context, self.model, self.plans = context, context.model, plans
        self.chosen: list[int] = []
        self.spent = 0
        self.relaxed = relaxed_check(context) if self.model.keep_solvable else None

    def unit_for(self, op: int) -> int | None:
        """The cheapest admissible unit containing `op`, or None (outside the surface, too dear, or fatal)."""
        for unit in sorted(self.model.by_operator.get(op, ()), key=lambda u: (self.model.costs[u], u)):
            if unit in self.chosen or self.spent + self.model.costs[unit] > self.model.budget:
                continue
            if self.model.keep_solvable and not stays_solvable(
                    self.context, self.relaxed, self.plans, self.model.operators_of([*self.chosen, unit])):
                continue
            return unit
        return None

    def take(self, unit: int) -> frozenset[int]:
        """Record the unit as removed; the operators it removes."""
        self.chosen.append(unit)
        self.spent += self.model.costs[unit]
        return self.model.units[unit].operators

    def full(self) -> bool:
        """No unit is cheap enough for the budget left."""
        return self.spent + min(self.model.costs, default=1) > self.model.budget
