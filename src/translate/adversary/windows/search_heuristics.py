"""The adversary's heuristics on the SAS task: blind, goal count, h_add and h_ff.

Goal count is the paper's h_CmonPred = |goal| - |goal ∩ s|. h_add and h_ff share one relaxed
exploration (a Dijkstra over facts with precondition counters); both ignore operators the
adversary has removed, so removals made during the attack steer the search at once.

The exploration runs in C++ (src/search/, via native_heuristics) when the library is built, else
in Python here; both give the same values. Ties are broken alike: facts are settled in increasing
(cost, fact index) order, a triggered action updates its effects in list order, and a fact's best
supporter is the first action that strictly lowers its cost.
"""

from __future__ import annotations

import heapq
import math
from typing import Callable, Sequence

from . import native_heuristics
from .task_view import TaskView

Heuristic = Callable[[Sequence[int]], float]
HEURISTICS = ("blind", "goalcount", "add", "ff")


class RelaxedExploration:
    """Facts are integers (variable offset + value); each operator becomes one relaxed action
    per distinct effect condition set, with the operator's preconditions plus those conditions.
    Axioms become zero-cost actions (rule body -> derived fact) under one extra, never removed
    operator slot, and every derived variable's default value is free: the relaxation then
    over-approximates derived facts too, so an infinite estimate is a true dead end.

    native: None uses the C++ exploration when its library loads, False never, True requires it
    (RuntimeError if missing). The `native` attribute says which one h_add and h_ff use."""

    def __init__(self, view: TaskView, native: bool | None = None) -> None:
        self.view = view
        offsets, total = [], 0
        for size in view.ranges:
            offsets.append(total)
            total += size
        self.offsets = offsets
        self.num_facts = total
        self.goal = [offsets[var] + value for var, value in view.goal]
        self.pre: list[list[int]] = []
        self.eff: list[list[int]] = []
        self.cost: list[int] = []
        self.op_of: list[int] = []
        self.pre_of: list[list[int]] = [[] for _ in range(total)]
        self.free: list[int] = []
        for index, op in enumerate(view.operators):
            pre_values = dict(op.pre)
            groups: dict[tuple, list[int]] = {(): []}
            for var, value in op.effects:
                if pre_values.get(var) != value:
                    groups[()].append(offsets[var] + value)
            for conditions, var, value in op.conditional:
                groups.setdefault(tuple(sorted(conditions)), []).append(offsets[var] + value)
            for conditions, effects in groups.items():
                if not effects:
                    continue
                facts = sorted({offsets[v] + x for v, x in (*op.pre, *conditions)})
                self._add(facts, effects, op.cost, index)
        self.axiom_slot = len(view.operators) if view.axiom_rules else None
        if self.axiom_slot is not None:
            for conditions, var, value in view.axiom_rules:
                self._add(sorted({offsets[v] + x for v, x in conditions}), [offsets[var] + value], 0, self.axiom_slot)
            for var, default in view.derived_defaults.items():
                self._add([], [offsets[var] + default], 0, self.axiom_slot)
        self._native = self._native_twin(native)
        self.native = self._native is not None

    def _native_twin(self, native: bool | None) -> native_heuristics.NativeExploration | None:
        if native is False:
            return None
        lib = native_heuristics.load()
        if lib is None:
            if native:
                raise RuntimeError(f"C++ relaxed exploration unavailable: {native_heuristics.load_error()}")
            return None
        return native_heuristics.NativeExploration(lib, self.offsets, self.num_facts, self.pre, self.eff,
                                                   self.cost, self.op_of, self.goal, len(self.alive()),
                                                   self.alive)

    def alive(self) -> list[bool]:
        """Which operator slots may be used: the view's operators, then the axioms' slot (always)."""
        return self.view.alive if self.axiom_slot is None else self.view.alive + [True]

    def _add(self, pre: list[int], eff: list[int], cost: int, op: int) -> None:
        action = len(self.pre)
        self.pre.append(pre)
        self.eff.append(eff)
        self.cost.append(cost)
        self.op_of.append(op)
        for fact in pre:
            self.pre_of[fact].append(action)
        if not pre:
            self.free.append(action)

    def explore(self, state: Sequence[int]) -> tuple[list[float], list[int]] | None:
        """h_add costs of all facts reached before the goal is, and each fact's best supporter;
        None when the goal is relaxed-unreachable."""
        alive, op_of = self.alive(), self.op_of
        pre, eff, pre_of, action_cost = self.pre, self.eff, self.pre_of, self.cost
        cost = [math.inf] * self.num_facts
        supporter = [-1] * self.num_facts
        remaining = [len(p) for p in pre]
        accumulated = [0.0] * len(pre)
        heap: list[tuple[float, int]] = []
        for var, value in enumerate(state):
            fact = self.offsets[var] + value
            cost[fact] = 0.0
            heap.append((0.0, fact))
        for action in self.free:
            if alive[op_of[action]]:
                for fact in eff[action]:
                    if action_cost[action] < cost[fact]:
                        cost[fact] = action_cost[action]
                        supporter[fact] = action
                        heap.append((cost[fact], fact))
        heapq.heapify(heap)
        goals_left = len(set(self.goal))
        goal_set = set(self.goal)
        done = [False] * self.num_facts
        while heap and goals_left:
            value, fact = heapq.heappop(heap)
            if done[fact]:
                continue
            done[fact] = True
            if fact in goal_set:
                goals_left -= 1
            for action in pre_of[fact]:
                accumulated[action] += value
                remaining[action] -= 1
                if remaining[action] == 0 and alive[op_of[action]]:
                    new = accumulated[action] + action_cost[action]
                    for effect in eff[action]:
                        if new < cost[effect]:
                            cost[effect] = new
                            supporter[effect] = action
                            heapq.heappush(heap, (new, effect))
        if goals_left:
            return None
        return cost, supporter

    def h_add(self, state: Sequence[int]) -> float:
        if self._native is not None:
            return self._native.h_add(state)
        return self.python_h_add(state)

    def h_ff(self, state: Sequence[int]) -> float:
        if self._native is not None:
            return self._native.h_ff(state)
        return self.python_h_ff(state)

    def python_h_add(self, state: Sequence[int]) -> float:
        explored = self.explore(state)
        if explored is None:
            return math.inf
        cost, _ = explored
        return sum(cost[fact] for fact in self.goal)

    def python_h_ff(self, state: Sequence[int]) -> float:
        explored = self.explore(state)
        if explored is None:
            return math.inf
        cost, supporter = explored
        chosen: set[int] = set()
        stack = [fact for fact in self.goal if supporter[fact] != -1]
        seen = set(stack)
        while stack:
            action = supporter[stack.pop()]
            if action in chosen:
                continue
            chosen.add(action)
            for fact in self.pre[action]:
                if fact not in seen and supporter[fact] != -1 and cost[fact] > 0:
                    seen.add(fact)
                    stack.append(fact)
        operators = {self.op_of[action]: self.cost[action] for action in chosen}
        return float(sum(operators.values()))


def make_heuristic(name: str, view: TaskView) -> Heuristic:
    """One of HEURISTICS as a function state -> estimate (math.inf for a recognized dead end)."""
    if name == "blind":
        return lambda state: 0.0
    if name == "goalcount":
        return lambda state: float(view.goal_count(state))
    if name in ("add", "ff"):
        exploration = RelaxedExploration(view)
        return exploration.h_add if name == "add" else exploration.h_ff
    raise ValueError(f"unknown heuristic {name!r}; expected one of {', '.join(HEURISTICS)}")


def is_native(heuristic: Heuristic) -> bool | None:
    """Whether a make_heuristic("add"/"ff") function runs in C++; None for the other heuristics."""
    owner = getattr(heuristic, "__self__", None)
    return owner.native if isinstance(owner, RelaxedExploration) else None
