"""Bidirectional uniform-cost search over BDD layers, and the plan through the best meeting state.

Each direction expands its cheapest open layer whole: the states first reached at cost g (with
zero-cost successors as sub-layers). A newly closed layer is intersected with every layer, closed or
open, of the other direction; each meeting is a plan of cost g + h, and the cheapest so far, U, is
optimal once the two cheapest open layers sum to U or more (a plan cheaper than U would cross
from a closed layer of one side to an open layer of the other, where the check would have met it).
The direction whose next layer is the smaller BDD goes next (on floortile that is mostly backwards).
"""

from __future__ import annotations

import functools
import math
import operator
import time
from dataclasses import dataclass, field
from typing import Any, AbstractSet, Callable

from .encoding import Encoding, Relation


# Live BDD nodes before the search gives up as out of memory: on tetris p03-4 the layers grow to
# 1.2 GB within a minute (about 160 bytes a node), while floortile p01-4-3-2 is solved in 72 MB. A racer that loses
# should not hold the memory the winner needs.
NODE_LIMIT = 1_000_000
CHECK_EVERY_S = 1.0


class NodeLimit(MemoryError):
    """The BDDs grew beyond the node limit."""


class OutOfTime(Exception):
    """The question's CPU seconds are spent (set_cpu_deadline)."""


_cpu_deadline = math.inf  # process CPU seconds at which the question being answered stops


def set_cpu_deadline(deadline: float | None) -> None:
    """The current question stops when the process's CPU seconds pass `deadline` (None: never). The searches
    look at it between BDD operations and raise OutOfTime, so a server answers "out of time" and stays up for
    the next question, where RLIMIT_CPU's SIGXCPU ended the process and the next question paid a new one's start."""
    global _cpu_deadline
    _cpu_deadline = math.inf if deadline is None else deadline


def check_cpu() -> None:
    """OutOfTime once the current question's CPU seconds are spent."""
    if time.process_time() > _cpu_deadline:
        raise OutOfTime


@dataclass
class Frontier:
    """One direction: open layers by cost, and the closed ones as sub-layers (zero-cost steps)."""

    forward: bool
    open: dict[int, Any]
    closed_layers: dict[int, list[Any]] = field(default_factory=dict)
    closed: Any = None

    def cheapest_open(self) -> float:
        return min(self.open) if self.open else math.inf


@dataclass
class Outcome:
    cost: float  # math.inf: no plan (within the bound, if one was given)
    plan: list[int]  # operator indices
    lower_bound: float
    proved_unsolvable: bool = False


class Search:
    def __init__(self, encoding: Encoding, removed: AbstractSet[int] = frozenset(),
                 bound: float = math.inf, report: Callable[[float], None] = lambda bound: None,
                 node_limit: int = NODE_LIMIT) -> None:
        self.node_limit = node_limit
        self._next_check = 0.0
        self.enc = encoding
        self.ops = encoding.kept(removed)
        self.relations = encoding.relations_without(removed)
        self.bound = bound  # exclusive, as FD's: only plans cheaper than it count
        self.report = report
        false = encoding.bdd.false
        self.sides = (Frontier(True, {0: encoding.init}, closed=false),
                      Frontier(False, {0: encoding.goal}, closed=false))
        self.best = math.inf
        self.meeting: tuple[Any, int, int] | None = None  # (states, forward cost, backward cost)

    def run(self) -> Outcome:
        reported = -1.0
        forward, backward = self.sides
        while True:
            lower = forward.cheapest_open() + backward.cheapest_open()  # of plans not found yet
            proved = min(lower, self.best)  # of the optimum
            if reported < proved < math.inf:
                reported = proved
                self.report(proved)
            if self.best <= lower or not forward.open or not backward.open:
                break
            if lower >= self.bound:
                return Outcome(math.inf, [], lower)
            side = min(self.sides, key=self._estimate)
            self.expand(side)
        if self.best == math.inf or self.best >= self.bound:
            bounded = self.bound < math.inf
            return Outcome(math.inf, [], math.inf if not bounded else self.bound, proved_unsolvable=not bounded)
        return Outcome(self.best, self._plan(), self.best)

    @staticmethod
    def _estimate(side: Frontier) -> tuple[float, bool]:
        """What the side's next step may cost: the size of the layer it would expand (deterministic,
        unlike seconds on a loaded machine)."""
        return side.open[min(side.open)].dag_size, not side.forward

    def expand(self, side: Frontier) -> None:
        """Close the side's cheapest open layer (with its zero-cost closure) and open its successors."""
        enc = self.enc
        false = enc.bdd.false
        g = min(side.open)
        layer = side.open.pop(g) & ~side.closed
        if layer == false:
            return
        sublayers = []
        new = layer
        while new != false:  # zero-cost closure: sub-layers of the same cost
            sublayers.append(new)
            side.closed |= new
            reached = self._successors(side, new, [r for r in self.relations if r.cost == 0])
            new = union(list(reached.values()) or [false]) & ~side.closed
        side.closed_layers[g] = sublayers
        everything = union(sublayers)
        self._meet(side, g, everything)
        paid = [r for r in self.relations if r.cost > 0 and g + r.cost < self.bound]
        for cost, image in self._successors(side, everything, paid).items():
            side.open[g + cost] = side.open.get(g + cost, false) | image

    def _successors(self, side: Frontier, states: Any, relations: list[Relation]) -> dict[int, Any]:
        """The states one step from `states` (forward: successors; backward: valid predecessors), by cost."""
        enc, false = self.enc, self.enc.bdd.false
        by_cost: dict[int, list[Any]] = {}
        for relation in relations:
            self._check_nodes()
            image = enc.successors(states, relation) if side.forward else enc.predecessors(states, relation)
            if image != false:
                by_cost.setdefault(relation.cost, []).append(image)
        images = {cost: union(found) for cost, found in by_cost.items()}
        if not side.forward:
            images = {cost: image & enc.valid for cost, image in images.items()}
        return images

    def _check_nodes(self) -> None:
        check_cpu()
        now = time.perf_counter()
        if now >= self._next_check:  # counting live nodes collects garbage first: not after every step
            self._next_check = now + CHECK_EVERY_S
            if len(self.enc.bdd) > self.node_limit:
                raise NodeLimit(f"more than {self.node_limit} BDD nodes")

    def _meet(self, side: Frontier, g: int, states: Any) -> None:
        other = self.sides[side.forward]  # sides = (forward, backward): the other one
        false = self.enc.bdd.false
        layers = [(h, layer) for h, subs in other.closed_layers.items() for layer in subs]
        layers += list(other.open.items())
        for h, layer in sorted(layers, key=lambda item: item[0]):
            if g + h >= self.best:
                break
            common = states & layer
            if common != false:
                self.best = g + h
                self.meeting = (common, g, h) if side.forward else (common, h, g)
                break

    def _plan(self) -> list[int]:
        common, g, h = self.meeting
        state = self.enc.one_state(common)
        forward, backward = self.sides
        return self._trace(forward, state, g)[::-1] + self._trace(backward, state, h)

    def _trace(self, side: Frontier, state: Any, cost: int) -> list[int]:
        """The operators from the side's start to `state`, reached there at `cost` (closed or open), in the
        order of that side's search (a forward trace comes out reversed)."""
        enc = self.enc
        false = enc.bdd.false
        steps = []
        sub = self._sublayer(side, state, cost)
        while not (cost == 0 and sub == 0):
            if sub > 0:
                candidates, previous = [op for op in self.ops if op.cost == 0], side.closed_layers[cost][sub - 1]
            else:
                candidates, previous = [op for op in self.ops if 0 < op.cost <= cost], None
            for op in candidates:
                before_cost = cost - op.cost
                target = previous if previous is not None else self._union(side, before_cost)
                if target is None:
                    continue
                found = (enc.preimage(state, op) if side.forward else enc.image(state, op)) & target
                if found != false:
                    state = enc.one_state(found)
                    steps.append(op.index)
                    cost = before_cost
                    sub = sub - 1 if previous is not None else self._sublayer(side, state, cost)
                    break
            else:
                raise RuntimeError("symbolic search: no predecessor on the trace (a bug)")
        return steps

    def _union(self, side: Frontier, cost: int) -> Any | None:
        subs = side.closed_layers.get(cost)
        return union(subs) if subs else None

    @staticmethod
    def _sublayer(side: Frontier, state: Any, cost: int) -> int:
        """Which closed sub-layer of `cost` holds `state`; 0 also for a state only in the open layer
        (reached from a closed layer of lower cost, like a first sub-layer)."""
        for index, layer in enumerate(side.closed_layers.get(cost, [])):
            if state & layer != state.bdd.false:
                return index
        return 0


def union(layers: list[Any]) -> Any:
    """The union of a nonempty list of BDDs."""
    return functools.reduce(operator.or_, layers)
