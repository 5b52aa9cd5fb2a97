"""A* over BDD buckets, guided by the goal distances of the task before any removal.

Removing operators only lengthens paths, so a state's distance to the goal in the whole task is a
lower bound in every attacked task, and a consistent one (it is itself a goal distance). The oracle's
questions all concern one task minus different removal sets: its backward layers are computed once
(`goal_distances`), written beside the oracle's calls (`store`/`load`), and each question is then a
forward A* whose buckets hold the states of one (f, g). Where a removal changes little, A* walks
almost straight to the goal. On floortile-opt14 p01-4-3-2 (compiled, one operator removed) a
question took 0.06-0.40 s of CPU instead of 1.5-1.7 s for the bidirectional search, after 1.2 s for
the layers once.
"""

from __future__ import annotations

import functools
import json
import math
import operator
import os
import time
from pathlib import Path
from typing import Any, AbstractSet, Callable

from .encoding import Encoding, Relation
from .search import NODE_LIMIT, NodeLimit, Outcome

INDEX = "layers.json"


def goal_distances(enc: Encoding, seconds: float, node_limit: int = NODE_LIMIT) -> list[tuple[int, Any]] | None:
    """The valid states by their exact goal distance in the whole task, cheapest first, every state that
    can reach the goal in some layer; None if the backward search does not end within `seconds` of CPU
    (CPU, so that a loaded machine does not decide whether later questions get A*)."""
    deadline = time.process_time() + seconds
    relations = enc.relations(enc.operators)
    free = [r for r in relations if r.cost == 0]
    paid = [r for r in relations if r.cost > 0]
    false = enc.bdd.false
    open_: dict[int, Any] = {0: enc.goal}
    closed = false
    layers = []
    while open_:
        if time.process_time() > deadline or len(enc.bdd) > node_limit:
            return None
        distance = min(open_)
        new = open_.pop(distance) & ~closed
        layer = false
        while new != false:  # zero-cost predecessors are at the same distance
            layer |= new
            closed |= new
            new = _union([enc.predecessors(new, r) for r in free], false) & enc.valid & ~closed
        if layer == false:
            continue
        layers.append((distance, layer))
        for relation in paid:
            before = enc.predecessors(layer, relation) & enc.valid & ~closed
            if before != false:
                cost = distance + relation.cost
                open_[cost] = open_.get(cost, false) | before
    return layers


def store(directory: Path, layers: list[tuple[int, Any]] | None, enc: Encoding) -> None:
    """Write the layers (None: the backward search did not end, so later calls need not try again);
    the index goes last, under a temporary name, so a reader sees all layers or none."""
    directory.mkdir(parents=True, exist_ok=True)
    for number, (_, layer) in enumerate(layers or []):
        enc.bdd.dump(str(directory / f"layer-{number}.dddmp"), [layer])
    temporary = directory / f".{INDEX}.{os.getpid()}"
    temporary.write_text(json.dumps({"complete": layers is not None,
                                     "distances": [distance for distance, _ in layers or []]}))
    temporary.replace(directory / INDEX)


def load(directory: Path, enc: Encoding) -> list[tuple[int, Any]] | None | bool:
    """The stored layers; None if they were not complete; False if nothing is stored yet."""
    index = directory / INDEX
    if not index.is_file():
        return False
    data = json.loads(index.read_text())
    if not data["complete"]:
        return None
    return [(distance, enc.bdd.load(str(directory / f"layer-{number}.dddmp"))[0])
            for number, distance in enumerate(data["distances"])]


class AStar:
    """One question: the cheapest plan avoiding `removed`, cheaper than `bound` (exclusive)."""

    def __init__(self, enc: Encoding, layers: list[tuple[int, Any]], removed: AbstractSet[int] = frozenset(),
                 bound: float = math.inf, report: Callable[[float], None] = lambda bound: None,
                 node_limit: int = NODE_LIMIT) -> None:
        self.enc, self.layers, self.bound, self.report = enc, layers, bound, report
        self.node_limit = node_limit
        self.ops = enc.kept(removed)
        self.by_cost: dict[int, list[Relation]] = {}  # zero-cost steps first: they stay in the bucket's g
        for relation in sorted(enc.relations(self.ops), key=lambda r: r.cost):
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
                self._add(g + step, _union(images, false) & ~closed)
        bounded = self.bound < math.inf
        return Outcome(math.inf, [], self.bound if bounded else math.inf, proved_unsolvable=not bounded)

    def _add(self, g: int, states: Any) -> None:
        """States reached at cost g, into their buckets by goal distance; those in no layer cannot reach
        the goal even in the whole task, and those at f >= bound cannot be on a plan that counts."""
        false = self.enc.bdd.false
        for distance, layer in self.layers:
            if states == false or g + distance >= self.bound:
                break
            part = states & layer
            if part != false:
                key = (g + distance, g)
                self.open[key] = self.open.get(key, false) | part
                states &= ~layer

    def _check_nodes(self) -> None:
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
            for op in self.ops:
                if op.cost > g:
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


def _union(sets: list[Any], false: Any) -> Any:
    return functools.reduce(operator.or_, sets, false)
