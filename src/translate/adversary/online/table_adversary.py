"""strategy=table: the online adversary of the paper's blackbox threat, with an online window table.

It runs no simulation: before each step it forms the window of the agent's last steps (the states
it saw and the operators applied) closed by its guess of the next operator, and when the table holds
that window it removes the cheapest affordable unit that takes the operator away, at once. With
keep=solvable a removal that would leave the agent without a plan (h^FF, then the model planner) is
not made. The predicted executed cost it reports is the relaxed estimate (h^FF) of what is left.
"""

from __future__ import annotations

import math

from ..core.removal import RemovalModel
from ..windows.canonical import window_from_trace
from ..windows.table import WindowTable
from .adversary import Adversary, Choice
from ..windows.estimate import RelaxedEstimate
from .prediction import AgentModel, Predictor
from .world import State, World


class TableAdversary(Adversary):
    def __init__(self, world: World, model: RemovalModel, predictor: Predictor, agent_model: AgentModel,
                 table: WindowTable, estimate: RelaxedEstimate, initial: State) -> None:
        super().__init__(predictor)
        self.world, self.model, self.agent_model = world, model, agent_model
        self.table, self.estimate = table, estimate
        self.states: list[State] = [initial]
        self.ops: list[int] = []
        self.matches = 0

    def observe(self, op: int, state: State) -> None:
        super().observe(op, state)
        self.ops.append(op)
        self.states.append(state)

    def _choose(self, state: State, removed: frozenset[int], spent: int, plan: tuple[int, ...]) -> Choice | None:
        op = plan[0]
        size = self.table.window_size
        states = [*self.states[-(size - 1):], self.world.apply(op, state)]
        ops = [*self.ops[-(size - 2):], op] if size > 2 else [op]
        if self.table.match(window_from_trace(self.world.view, states, ops)) is None:
            return None
        self.matches += 1
        units = self.model.affordable(self.model.by_operator.get(op, ()), spent)
        for unit in sorted(units, key=lambda u: (self.model.costs[u], u)):
            gone = removed | self.model.operators_of((unit,))
            h = self.estimate.h_ff(state, gone)
            if self.model.keep_solvable:
                if h == math.inf:
                    self.relaxed_dead_ends += 1
                    continue
                self.evaluations += 1
                if not self.agent_model.plan(state, gone).solved:
                    continue
            return Choice(0, (unit,), h)
        return None
