"""The SAS task as a world the agent acts in: states, applicable operators, their effects, the goal.

Derived variables (axioms) would need FD's axiom evaluation after each step; tasks with axioms are
refused with FD's "unsupported" code rather than executed wrongly.
"""

from __future__ import annotations

from fast_downward.translate.sas_tasks import SASTask

from ...errors import UnsupportedTask

State = tuple[int, ...]


class World:
    def __init__(self, task: SASTask) -> None:
        if task.axioms:
            raise UnsupportedTask("mode=online does not execute tasks with axioms (derived predicates) yet")
        self.operators = task.operators
        self.initial: State = tuple(task.init.values)
        self.goal = tuple(task.goal.pairs)
        self.unit_cost = not task.metric

    def cost(self, op: int) -> int:
        """FD's cost of the operator (1 each when the task has no action costs)."""
        return 1 if self.unit_cost else self.operators[op].cost

    def applicable(self, op: int, state: State) -> bool:
        operator = self.operators[op]
        return (all(state[var] == value for var, value in operator.prevail)
                and all(pre == -1 or state[var] == pre for var, pre, _, _ in operator.pre_post))

    def apply(self, op: int, state: State) -> State:
        """The successor state; effects whose conditions hold in `state` fire."""
        successor = list(state)
        for var, _, post, condition in self.operators[op].pre_post:
            if all(state[c_var] == c_value for c_var, c_value in condition):
                successor[var] = post
        return tuple(successor)

    def is_goal(self, state: State) -> bool:
        return all(state[var] == value for var, value in self.goal)

    def walk(self, state: State, plan: tuple[int, ...]) -> list[State]:
        """The states along `plan` from `state`, `state` first (a plan FD found is applicable)."""
        states = [state]
        for op in plan:
            states.append(self.apply(op, states[-1]))
        return states

    def plan_cost(self, plan: tuple[int, ...]) -> int:
        return sum(self.cost(op) for op in plan)
