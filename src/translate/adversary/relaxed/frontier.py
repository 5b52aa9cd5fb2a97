"""The Pareto frontier of an attack: for each budget, the best removal's optimal plan cost.

Budgets are the costs some set of units adds up to (every integer with unit costs), in increasing
order, so the first budget at which a new optimum appears is the cheapest way to force it: a
Pareto point (budget, optimum). The frontier ends where the task becomes unsolvable (proved), where
the surface is exhausted, at the largest budget asked for, or when the time runs out (said so).
One interdiction solver serves every budget: its pool of plans only grows.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .interdiction import InterdictionSolver, Outcome


def budgets(costs: list[int], limit: int) -> list[int]:
    """Every total cost of a set of units, up to `limit`, ascending."""
    reachable = {0}
    for cost in costs:
        reachable |= {total + cost for total in reachable if total + cost <= limit}
    return sorted(reachable)


@dataclass
class Frontier:
    rows: list[dict[str, Any]] = field(default_factory=list)  # one per budget tried
    points: list[dict[str, Any]] = field(default_factory=list)  # the Pareto points
    complete: bool = False  # every budget answered and proved, up to the end

    @property
    def open_because(self) -> str | None:
        """Why not complete: the last, unproved row's oracle status (timeout, out-of-memory, ...)."""
        return None if self.complete or not self.rows else self.rows[-1]["open_because"]


def frontier(solver: InterdictionSolver, limit: int) -> Frontier:
    """Best removals at every budget <= limit (with keep=solvable: the finite optima)."""
    model, names = solver.model, [op.name for op in solver.oracle.task.operators]
    result = Frontier()
    previous: Outcome | None = None
    for budget in budgets(model.costs, min(limit, sum(model.costs))):
        outcome = solver.best_removal(budget, start=previous)
        units = sorted(outcome.removed)
        row = {"k": budget, "optimal_cost": outcome.cost, "unsolvable": outcome.unsolvable,
               "proved": outcome.proved, "open_because": None if outcome.proved else outcome.failure,
               "removed": sorted(names[op] for op in model.operators_of(units)),
               "units": [model.units[u].name for u in units], "budget_used": model.cost_of(units)}
        result.rows.append(row)
        if not outcome.proved:
            return result
        if previous is None or outcome.unsolvable or (outcome.cost or 0) > (previous.cost or 0):
            result.points.append({"budget": budget, "optimum": None if outcome.unsolvable else outcome.cost,
                                  "removed": row["units"] if not model.is_plain else row["removed"]})
        previous = outcome
        if outcome.unsolvable:
            break
    result.complete = True
    return result
