"""A* over BDD buckets, guided by the goal distances of the task before any removal (distances.py).

Removing operators only lengthens paths, so a state's distance to the goal in the whole task is a
lower bound in every attacked task, and a consistent one (it is itself a goal distance). Each question
is a forward A* whose buckets hold the states of one (f, g). Where a removal changes little, A* walks
almost straight to the goal. On floortile-opt14 p01-4-3-2 (compiled, one operator removed) a
question took 0.06-0.40 s of CPU instead of 1.5-1.7 s for the bidirectional search, after 1.2 s for
the layers once.
"""

from __future__ import annotations

import bisect
import math
import time
from typing import Any, AbstractSet, Callable

from .distances import Layers
from .encoding import Encoding, Relation
from .search import NODE_LIMIT, NodeLimit, Outcome, check_cpu, union


class AStar:
    """One question: the cheapest plan avoiding `removed`, cheaper than `bound` (exclusive)."""

    def __init__(self, enc: Encoding, layers: Layers, removed: AbstractSet[int] = frozenset(),
                 bound: float = math.inf, report: Callable[[float], None] = lambda bound: None,
                 node_limit: int = NODE_LIMIT) -> None:
        self.enc, self.layers, self.bound, self.report = enc, layers, bound, report
        self.distances = [distance for distance, _ in layers]  # ascending
        self.node_limit = node_limit
        self.ops = enc.kept(removed)
        self.by_cost: dict[int, list[Relation]] = {}  # zero-cost steps first: they stay in the bucket's g
        for relation in sorted(enc.relations_without(removed), key=lambda r: r.cost):
            self.by_cost.setdefault(relation.cost, []).append(relation)
        self.open: dict[tuple[int, int], Any] = {}  # (f, g) -> states
        self.expanded: list[tuple[int, Any]] = []  # (g, states) in the order of expansion
        self._next_check = 0.0

    def run(self) -> Outcome:
        enc, false = self.enc, self.enc.bdd.false
        self._add(0, enc.init)
        closed = false
        reported = -1.0
        while self.open:
            f, g = min(self.open, key=lambda key: (key[0], -key[1]))
            if f >= self.bound:
                return Outcome(math.inf, [], self.bound)
            if f > reported:
                reported = f
                self.report(f)
            states = self.open.pop((f, g)) & ~closed
            if states == false:
                continue
            closed |= states
            self.expanded.append((g, states))
            reached = states & enc.goal
            if reached != false:
                return Outcome(g, self._plan(enc.one_state(reached)), g)
            for step, relations in self.by_cost.items():
                self._check_nodes()
                images = [enc.successors(states, r) for r in relations]
                self._add(g + step, union(images) & ~closed, f - g - step)  # each cost has a relation
        bounded = self.bound < math.inf
        return Outcome(math.inf, [], self.bound if bounded else math.inf, proved_unsolvable=not bounded)

    def _add(self, g: int, states: Any, nearest: float = 0) -> None:
        """States reached at cost g, into their buckets by goal distance; those in no layer cannot reach
        the goal even in the whole task, and those at f >= bound cannot be on a plan that counts.

        The distances are consistent (a step of cost c lowers one by at most c), so successors of states
        at distance h are at `nearest` = h - c or more: the layers below are not looked at."""
        false = self.enc.bdd.false
        for distance, layer in self.layers[bisect.bisect_left(self.distances, nearest):]:
            if states == false or g + distance >= self.bound:
                break
            part = states & layer
            if part != false:
                key = (g + distance, g)
                self.open[key] = self.open.get(key, false) | part
                states &= ~layer

    def _check_nodes(self) -> None:
        check_cpu()
        now = time.perf_counter()
        if now >= self._next_check:
            self._next_check = now + 1.0
            if len(self.enc.bdd) > self.node_limit:
                raise NodeLimit(f"more than {self.node_limit} BDD nodes")

    def _plan(self, state: Any) -> list[int]:
        """Back from `state` (in the last expanded set) to the initial state: each step finds an operator
        and a predecessor among the sets expanded before, at g minus the operator's cost."""
        enc, false = self.enc, self.enc.bdd.false
        steps: list[int] = []
        position = len(self.expanded) - 1
        while state & enc.init == false:
            g = self.expanded[position][0]
            may_reach = enc.may_reach(state)
            for op in self.ops:
                if op.cost > g or not may_reach(op):
                    continue
                before = enc.preimage(state, op)
                found = next((index for index in range(position - 1, -1, -1)
                              if self.expanded[index][0] == g - op.cost
                              and before & self.expanded[index][1] != false), None)
                if found is not None:
                    state = enc.one_state(before & self.expanded[found][1])
                    steps.append(op.index)
                    position = found
                    break
            else:
                raise RuntimeError("symbolic A*: no predecessor on the trace (a bug)")
        return steps[::-1]

