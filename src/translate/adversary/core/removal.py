"""The removal model every method honours: what the adversary may remove, in which units, at what cost.

A *unit* is a set of grounded operators that go together (one operator; every drive over a closed
road; a Stackelberg leader action's effect on the agent's task) with a cost. The *surface* is the
set of units the adversary controls; `k` is the budget in cost units; `keep=solvable` forbids
removals that leave no plan. With no surface, no units file and operator units of cost 1 (the
default), the model is "any k operators", as before, and unit i is operator i.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Sequence


@dataclass(frozen=True)
class Unit:
    """One removable thing: its name (as the user wrote or FD named it), the operators it removes, its
    cost, and the static facts of the initial state it deletes (whose operators are the ones removed)."""

    name: str
    operators: frozenset[int]
    cost: int = 1
    facts: tuple[str, ...] = ()

    def as_json(self, operator_names: Sequence[str]) -> dict[str, Any]:
        return {"name": self.name, "cost": self.cost,
                "operators": sorted(operator_names[i] for i in self.operators),
                **({"facts": list(self.facts)} if self.facts else {})}


@dataclass
class RemovalModel:
    """The units the adversary may remove (its surface), the budget, and whether the task must stay solvable."""

    units: list[Unit]
    budget: int
    keep_solvable: bool = False
    kind: str = "operator"  # operator | fact | named (units file) | stackelberg
    surface_text: str | None = None  # the patterns or file the user gave
    operator_count: int = 0  # operators of the task (for the report: how many the surface admits)
    notes: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.by_operator: dict[int, list[int]] = {}
        for index, unit in enumerate(self.units):
            for op in unit.operators:
                self.by_operator.setdefault(op, []).append(index)
        self.costs = [unit.cost for unit in self.units]

    @property
    def weights(self) -> list[int] | None:
        """The unit costs for a weighted hitting set, or None when every unit costs 1 (sizes suffice)."""
        return None if all(cost == 1 for cost in self.costs) else self.costs

    @property
    def is_plain(self) -> bool:
        """Any operator, one at a time, cost 1: unit i is operator i (the model of every method before)."""
        return (self.kind == "operator" and self.surface_text is None and not self.keep_solvable
                and len(self.units) == self.operator_count and all(c == 1 for c in self.costs))

    def operators_of(self, units: Iterable[int]) -> frozenset[int]:
        """The operators that removing these units removes."""
        return frozenset().union(*(self.units[u].operators for u in units)) if units else frozenset()

    def cost_of(self, units: Iterable[int]) -> int:
        return sum(self.costs[u] for u in set(units))

    def units_meeting(self, operators: Iterable[int]) -> frozenset[int]:
        """The units whose removal takes away at least one of these operators (a plan they break)."""
        return frozenset(u for op in operators for u in self.by_operator.get(op, ()))

    def affordable(self, units: Iterable[int], spent: int = 0) -> list[int]:
        """Units that fit the budget left after `spent`, in index order."""
        left = self.budget - spent
        return [u for u in dict.fromkeys(units) if self.costs[u] <= left]

    def remapped(self, kept: Sequence[int], used: Iterable[int], budget: int) -> tuple[RemovalModel, list[int]]:
        """The model of a task that keeps only operators `kept` (in order), without the units `used`,
        with `budget` left (for fill=); and, per new unit, its index here."""
        position = {op: i for i, op in enumerate(kept)}
        used = set(used)
        back = [u for u, unit in enumerate(self.units) if u not in used and unit.operators & position.keys()]
        units = [Unit(self.units[u].name, frozenset(position[o] for o in self.units[u].operators if o in position),
                      self.units[u].cost, self.units[u].facts) for u in back]
        return RemovalModel(units, budget, self.keep_solvable, self.kind, self.surface_text, len(kept)), back

    def report(self, chosen: Sequence[int], operator_names: Sequence[str]) -> dict[str, Any]:
        """The report's threat-model keys for the units removed."""
        admitted = self.operators_of(range(len(self.units)))
        return {"unit": self.kind, "keep": "solvable" if self.keep_solvable else "any",
                "budget": self.budget, "budget_used": self.cost_of(chosen),
                "surface": {"patterns": self.surface_text, "units": len(self.units),
                            "operators": len(admitted), "of_operators": self.operator_count},
                "units": [self.units[u].as_json(operator_names) for u in chosen]}


def plain_model(operator_names: Sequence[str], k: int, keep_solvable: bool = False) -> RemovalModel:
    """Every operator its own unit of cost 1: the default (with keep=solvable, no longer plain)."""
    return RemovalModel([Unit(name, frozenset({i})) for i, name in enumerate(operator_names)], k, keep_solvable,
                        operator_count=len(operator_names))
