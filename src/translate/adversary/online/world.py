"""The SAS task as a world the agent acts in: states, applicable operators, their effects, the goal.

Derived variables (axioms) would need FD's axiom evaluation after each step; tasks with axioms are
refused with FD's "unsupported" code rather than executed wrongly.
"""

from __future__ import annotations

from fast_downward.translate.sas_tasks import SASTask

from ...errors import UnsupportedTask
from ..windows.task_view import TaskView

State = tuple[int, ...]


class World:
    """The task's compiled operators (through the adversary's TaskView, which every stage shares) as
    the rules of the world; also the view the adversary's estimates and windows read."""

    def __init__(self, task: SASTask) -> None:
        if task.axioms:
            raise UnsupportedTask("mode=online does not execute tasks with axioms (derived predicates) yet")
        self.view = TaskView(task)
        self.initial: State = tuple(task.init.values)
        self.unit_cost = not task.metric

    def cost(self, op: int) -> int:
        """FD's cost of the operator (1 each when the task has no action costs)."""
        return self.view.cost(op)

    def applicable(self, op: int, state: State) -> bool:
        return all(state[var] == value for var, value in self.view.operators[op].pre)

    def apply(self, op: int, state: State) -> State:
        """The successor state; effects whose conditions hold in `state` fire."""
        return self.view.successor(state, op)

    def is_goal(self, state: State) -> bool:
        return self.view.is_goal(state)

    def walk(self, state: State, plan: tuple[int, ...]) -> list[State]:
        """The states along `plan` from `state`, `state` first (a plan FD found is applicable)."""
        states = [state]
        for op in plan:
            states.append(self.apply(op, states[-1]))
        return states

    def plan_cost(self, plan: tuple[int, ...]) -> int:
        return sum(self.cost(op) for op in plan)
