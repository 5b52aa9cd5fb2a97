"""A cheap first look at a removal: h^FF from a state of the agent without the removed operators.

Simulating the agent's re-plan is one FD search per candidate (seconds on barman or floortile); the
relaxed estimate is a C++ exploration (milliseconds). An infinite estimate proves the agent has no
plan left (the relaxation only adds plans), so dead ends need no search; the others are ranked by
the estimate and only the best few are simulated (the online look-ahead, the window method's
select=damage).
"""

from __future__ import annotations

from typing import AbstractSet

from .search_heuristics import RelaxedExploration
from .task_view import State, TaskView


class RelaxedEstimate:
    """h^FF of a state without some operators, over `view` (its operators are switched off and on)."""

    def __init__(self, view: TaskView) -> None:
        self.view = view
        self.exploration = RelaxedExploration(self.view)
        self._cache: dict[tuple[State, frozenset[int]], float] = {}

    def h_ff(self, state: State, removed: AbstractSet[int]) -> float:
        key = (state, frozenset(removed))
        if key not in self._cache:
            alive = self.view.alive
            for op in removed:
                alive[op] = False
            try:
                self._cache[key] = self.exploration.h_ff(state)
            finally:
                for op in removed:
                    alive[op] = True
        return self._cache[key]
