"""Smallest disjunctive action landmarks of the delete relaxation.

A set of operators meeting every relaxed plan leaves the goal unreachable in the relaxation
(h^max infinite) once removed, so the task is unsolvable. An implicit hitting-set loop over
relaxed plans, by increasing size, finds a smallest such set. Relaxed plans cost one
reachability sweep each, no planner call, which makes this the cheap first question of every
exact attack: when it answers, the attack is optimal and proved without searching.
"""

from __future__ import annotations

from typing import Callable

from .hitting_sets import find_hitting_set
from ..core.removal import RemovalModel
from .reachability import RelaxedTask


class RelaxedLandmarks:
    """Answers 'a smallest relaxed landmark of size <= limit', keeping its relaxed plans."""

    def __init__(self, relaxed: RelaxedTask, model: RemovalModel | None = None) -> None:
        self.relaxed = relaxed
        self.model = model  # None: operators are the units, each of cost 1
        self.plans: list[frozenset[int]] = []  # relaxed plans, as the units that break each
        self._none_up_to = -1  # proved: no landmark of this size or smaller
        self._found: frozenset[int] | None = None

    def smallest(self, limit: int, expired: Callable[[], bool]) -> tuple[frozenset[int] | None, bool]:
        """(a cheapest landmark (units) of cost <= limit or None, whether that answer is proved)."""
        costs = None if self.model is None else self.model.weights
        if self._found is not None:
            cost = len(self._found) if costs is None else sum(costs[u] for u in self._found)
            return (self._found, True) if cost <= limit else (None, True)
        for size in range(self._none_up_to + 1, limit + 1):
            while True:
                if expired():
                    return None, False
                candidate = find_hitting_set(self.plans, size, costs)
                if candidate is None:
                    break
                removed = candidate if self.model is None else self.model.operators_of(candidate)
                plan = self.relaxed.relaxed_plan(removed)
                if plan is None:
                    self._found = candidate
                    return candidate, True
                self.plans.append(plan if self.model is None else self.model.units_meeting(plan))
            self._none_up_to = size
        return None, True
