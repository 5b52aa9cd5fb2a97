"""The window method's damage policy: does removing a matched operator hurt, relaxedly?"""

from __future__ import annotations

from typing import Sequence

from .search_heuristics import RelaxedExploration
from .task_view import TaskView


class RelaxedDamage:
    """Would removing one operator hurt from a given state? h_add with and without it.

    A cheap relaxed stand-in for re-planning: an operator with an equally cheap relaxed
    alternative (a symmetric truck, another route) leaves h_add unchanged; one the state's
    relaxed plan depends on raises it, up to infinity when nothing else reaches the goal.
    """

    def __init__(self, view: TaskView) -> None:
        self.view = view
        self.h_add = RelaxedExploration(view).h_add
        self.checks = 0

    def hurts(self, state: Sequence[int], op: int) -> bool:
        self.checks += 1
        if not self.view.alive[op]:
            return False
        before = self.h_add(state)
        self.view.alive[op] = False
        try:
            after = self.h_add(state)
        finally:
            self.view.alive[op] = True
        return after > before
