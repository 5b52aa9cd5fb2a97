"""The online adversary: before each step, look along the agent's predicted plan for the removal that
hurts most, and spend budget only when that is now.

For each step i of the predicted plan (up to `horizon`; a fresh plan whole), and each affordable unit
that takes away the operator the agent will apply there, it simulates the agent's re-plan from the
state it will stand in: the predicted executed cost is the cost up to step i plus the re-plan's cost
(infinite when the agent finds no plan; with keep=solvable such removals are not allowed). The best step wins; when it
is the next step, the unit is removed now, else the adversary waits. On ties an adversary whose
prediction is the agent's own search (informed, agent-heuristic) waits for the latest step: the agent
is then further from any detour and the budget left can strike again; a blackbox adversary, whose
prediction may be wrong, takes the earliest. When no single removal raises the cost (two equal roads),
it chains up to `depth` removals at one step: block the next operator, then the one the agent turns
to instead, which is what an adversary watching the agent could do one re-plan after another.

Simulations are FD searches; candidates are first estimated with h^FF (estimate.py): a relaxed dead
end is certain and needs no search, and of the look-ahead's candidates only the `simulate` best
estimates are simulated. A fresh plan is simulated whole when a quarter of the time left affords it
(h^FF is often flat, as on barman), else screened the same way.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import AbstractSet, Callable, Sequence

from ..core.removal import RemovalModel
from ..oracle.fd_search import DEFINITIVE, UNSOLVABLE, PlanResult, parallel_map
from ..windows.estimate import RelaxedEstimate
from .prediction import AgentModel, Predictor
from .world import State, World


@dataclass(frozen=True)
class Choice:
    """Units to remove at step `offset` ahead of the agent, and the executed cost they are predicted to give."""

    offset: int
    units: tuple[int, ...]
    value: float


class Adversary:
    """What the execution loop asks of an online adversary: watch the agent, decide before each step.
    A strategy implements `_choose` on the predicted plan; the time it takes is counted here."""

    def __init__(self, predictor: Predictor) -> None:
        self.predictor = predictor
        self.seconds = 0.0
        self.evaluations = self.relaxed_dead_ends = 0

    def observe(self, op: int, state: State) -> None:
        """The agent applied `op` and stands in `state`."""
        self.predictor.observe(op)

    def forget(self) -> None:
        """Units were removed: the agent re-plans, the guess of its plan is made again."""
        self.predictor.forget()

    def decide(self, state: State, removed: frozenset[int], spent: int,
               agent_plan: tuple[int, ...]) -> Choice | None:
        """The units to remove before the agent's next step (None: wait)."""
        start = time.monotonic()
        try:
            plan = self.predictor.predict(state, removed, agent_plan)
            return self._choose(state, removed, spent, plan) if plan else None
        finally:
            self.seconds += time.monotonic() - start

    def _choose(self, state: State, removed: frozenset[int], spent: int, plan: tuple[int, ...]) -> Choice | None:
        raise NotImplementedError


class OnlineAdversary(Adversary):
    def __init__(self, world: World, model: RemovalModel, predictor: Predictor, agent_model: AgentModel,
                 horizon: int | None, depth: int, jobs: int, prefer_late: bool,
                 estimate: RelaxedEstimate | None = None, simulate: int | None = None,
                 affordable_searches: Callable[[], float] = lambda: math.inf) -> None:
        super().__init__(predictor)
        self.affordable_searches = affordable_searches
        self.world, self.model, self.agent_model = world, model, agent_model
        self.prefer_late = prefer_late
        self.estimate, self.simulate = estimate, simulate
        self.horizon, self.depth, self.jobs = horizon, depth, max(1, jobs)
        self._fresh = True  # the agent's plan is new: the first decision on it

    def forget(self) -> None:
        super().forget()
        self._fresh = True

    def _choose(self, state: State, removed: frozenset[int], spent: int, plan: tuple[int, ...]) -> Choice | None:
        best = self._best(state, removed, spent, plan)
        return best if best is not None and best.offset == 0 else None

    def _best(self, state: State, removed: frozenset[int], spent: int, plan: tuple[int, ...]) -> Choice | None:
        # a fresh plan is looked at whole, every step simulated when a quarter of the time left affords
        # it (h^FF is often flat, as on barman): the offline bruteforce scan, with the agent's own rule
        # (it re-plans only when its next operator is gone); later decisions look `horizon` steps ahead
        # and simulate the best `simulate` by h^FF, and what was simulated before
        fresh, self._fresh = self._fresh, False
        steps = plan if fresh or not self.horizon else plan[: self.horizon]
        states = self.world.walk(state, steps)
        prefix = [0.0]
        for op in plan:
            prefix.append(prefix[-1] + self.world.cost(op))
        baseline = prefix[-1]
        singles = list(dict.fromkeys((i, (u,)) for i, op in enumerate(steps)
                                     for u in self._candidates(op, removed, spent)))
        whole = fresh and len(singles) <= self.jobs * self.affordable_searches()
        values = self._values(singles, states, removed, prefix, screen=not whole)
        best = _best_of(values, baseline, self.prefer_late)
        if best is None and self.depth > 1:
            best = _best_of(self._chains(values, states, removed, spent, prefix), baseline, self.prefer_late)
        return best

    def _candidates(self, op: int, removed: AbstractSet[int], spent: int, used: Sequence[int] = ()) -> list[int]:
        """Affordable units, not yet removed, that take away `op`."""
        units = [u for u in self.model.by_operator.get(op, ()) if u not in used]
        return self.model.affordable(units, spent + self.model.cost_of(used))

    def _screened(self, moves: list[tuple[int, tuple[int, ...]]], states: list[State], removed: frozenset[int],
                  prefix: list[float], limit: int | None) -> tuple[list[tuple[int, tuple[int, ...]]],
                                                               list[tuple[Choice, PlanResult]]]:
        """The moves worth simulating (those simulated before, then the best `limit` by h^FF; all with
        None), and the relaxed dead ends, certain without a search (dropped with keep=solvable)."""
        if self.estimate is None:
            return moves, []
        estimated, dead, known = [], [], []
        for i, units in moves:
            gone = removed | self.model.operators_of(units)
            if self.agent_model.known(states[i], gone):  # simulated before (a target it waits for): free
                known.append((i, units))
                continue
            h = self.estimate.h_ff(states[i], gone)
            if h == math.inf:
                self.relaxed_dead_ends += 1
                if not self.model.keep_solvable:
                    dead.append((Choice(i, units, math.inf), PlanResult(UNSOLVABLE)))
            else:
                estimated.append((prefix[i] + h, i, units))
        estimated.sort(key=lambda entry: -entry[0])
        chosen = estimated[:limit] if limit else estimated
        return known + [(i, units) for _, i, units in chosen], dead

    def _values(self, moves: list[tuple[int, tuple[int, ...]]], states: list[State], removed: frozenset[int],
                prefix: list[float], screen: bool = True) -> list[tuple[Choice, PlanResult]]:
        """Each move's predicted executed cost, with the simulated re-plan (keep=solvable drops moves
        that leave the agent no plan; moves whose re-plan gave no answer are dropped); `screen`: only
        the best `simulate` by h^FF are simulated."""
        moves, scored = self._screened(moves, states, removed, prefix, self.simulate if screen else None)
        queries = [(states[i], removed | self.model.operators_of(units)) for i, units in moves]
        results = self._plans(queries)
        for (i, units), result in zip(moves, results):
            if result.status not in DEFINITIVE:
                continue
            if not result.solved and self.model.keep_solvable:
                continue
            value = prefix[i] + result.cost if result.solved else math.inf
            scored.append((Choice(i, units, value), result))
        return scored

    def _chains(self, values: list[tuple[Choice, PlanResult]], states: list[State], removed: frozenset[int],
                spent: int, prefix: list[float]) -> list[tuple[Choice, PlanResult]]:
        """Longer chains at one step: after each removal, block the first operator of the simulated re-plan."""
        frontier = [(choice, result) for choice, result in values if result.solved and result.plan]
        chained: list[tuple[Choice, PlanResult]] = []
        for _ in range(self.depth - 1):
            moves = []
            for choice, result in frontier:
                for u in self._candidates(result.plan[0], removed, spent, choice.units):
                    moves.append((choice.offset, (*choice.units, u)))
            scored = self._values(list(dict.fromkeys(moves)), states, removed, prefix)
            chained += scored
            frontier = [(c, r) for c, r in scored if r.solved and r.plan]
        return chained

    def _plans(self, queries: list[tuple[State, frozenset[int]]]) -> list[PlanResult]:
        self.evaluations += len(queries)
        return parallel_map(self.agent_model.plan, queries, self.jobs)


def _best_of(scored: list[tuple[Choice, PlanResult]], baseline: float, prefer_late: bool) -> Choice | None:
    """The move with the highest predicted cost above `baseline`; on ties the latest (or the earliest)
    step, then the fewest units."""
    better = [choice for choice, _ in scored if choice.value > baseline]
    if not better:
        return None
    return min(better, key=lambda c: (-c.value, -c.offset if prefer_late else c.offset, len(c.units)))
