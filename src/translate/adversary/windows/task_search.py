"""The adversary's own forward search: breadth-first, A* and greedy best-first.

It is deliberately simple (the paper's adversary runs a self-made planner, weaker than FD),
but it exposes what the window attack needs: a hook called for every generated successor,
with the parent node, so the caller can read the parent chain and form the windows that end
there; the hook may remove an operator, which the search then never applies again.
"""

from __future__ import annotations

import heapq
import math
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Callable, Sequence

from .search_heuristics import Heuristic, make_heuristic
from .task_view import State, TaskView

ALGORITHMS = ("bfs", "astar", "gbfs")
# on_generate(search, parent node, operator, child state) -> True to prune this edge
GenerateHook = Callable[["Search", int, int, State], bool]

GOAL, EXHAUSTED, STOPPED, LIMIT = "goal", "exhausted", "stopped", "limit"


@dataclass
class SearchOutcome:
    status: str
    plan: list[int] = field(default_factory=list)
    cost: float | None = None
    expansions: int = 0
    generated: int = 0
    seconds: float = 0.0

    @property
    def expansions_per_second(self) -> float:
        return self.expansions / self.seconds if self.seconds > 0 else 0.0


class Search:
    """One search over a TaskView. Nodes are integers; node 0 is the initial state."""

    def __init__(self, view: TaskView, algorithm: str = "astar", heuristic: str | Heuristic = "blind",
                 on_generate: GenerateHook | None = None, max_expansions: int | None = None,
                 deadline: float | None = None) -> None:
        if algorithm not in ALGORITHMS:
            raise ValueError(f"unknown search {algorithm!r}; expected one of {', '.join(ALGORITHMS)}")
        self.view = view
        self.algorithm = algorithm
        self.h = make_heuristic(heuristic, view) if isinstance(heuristic, str) else heuristic
        self.on_generate = on_generate
        self.max_expansions = max_expansions
        self.deadline = deadline  # time.monotonic() value
        self.states: list[State] = [view.init]
        self.parent: list[int] = [-1]
        self.op: list[int] = [-1]
        self.g: list[float] = [0.0]
        self.depth: list[int] = [0]
        self.node_of: dict[State, int] = {view.init: 0}
        self._stopped = False
        self.outcome = SearchOutcome(EXHAUSTED)  # live while running: hooks read its expansions

    def stop(self) -> None:
        """Ask the search to return after the current successor."""
        self._stopped = True

    def remove_operator(self, index: int) -> None:
        self.view.remove(index)

    def chain(self, node: int, length: int) -> list[int]:
        """Up to `length` nodes ending at `node`, oldest first, following parents."""
        nodes = []
        while node != -1 and len(nodes) < length:
            nodes.append(node)
            node = self.parent[node]
        nodes.reverse()
        return nodes

    def plan_to(self, node: int) -> list[int]:
        ops = []
        while self.parent[node] != -1:
            ops.append(self.op[node])
            node = self.parent[node]
        ops.reverse()
        return ops

    def _new_node(self, state: State, parent: int, op: int, g: float) -> int:
        node = len(self.states)
        self.states.append(state)
        self.parent.append(parent)
        self.op.append(op)
        self.g.append(g)
        self.depth.append(self.depth[parent] + 1)
        self.node_of[state] = node
        return node

    def run(self) -> SearchOutcome:
        start = time.monotonic()
        outcome = self._run()
        outcome.seconds = time.monotonic() - start
        if outcome.status == GOAL:
            outcome.cost = sum(self.view.cost(op) for op in outcome.plan)
        return outcome

    def _run(self) -> SearchOutcome:
        view, hook = self.view, self.on_generate
        outcome = self.outcome = SearchOutcome(EXHAUSTED)
        if view.is_goal(view.init):
            outcome.status = GOAL
            return outcome
        best_first = self.algorithm != "bfs"
        h0 = self.h(view.init)
        if h0 == math.inf:
            return outcome
        open_heap: list[tuple[float, float, int, int]] = [(h0, h0, 0, 0)]
        queue: deque[int] = deque([0])
        closed: set[int] = set()
        counter = 0
        use_g = self.algorithm == "astar"
        while (open_heap if best_first else queue):
            if best_first:
                _, _, _, node = heapq.heappop(open_heap)
                if node in closed:
                    continue
                if view.is_goal(self.states[node]):
                    outcome.status, outcome.plan = GOAL, self.plan_to(node)
                    return outcome
                closed.add(node)
            else:
                node = queue.popleft()
            outcome.expansions += 1
            if self.max_expansions is not None and outcome.expansions > self.max_expansions:
                outcome.status = LIMIT
                return outcome
            if self.deadline is not None and outcome.expansions % 64 == 0 and time.monotonic() > self.deadline:
                outcome.status = LIMIT
                return outcome
            state, g = self.states[node], self.g[node]
            for op in list(view.applicable(state)):
                if not view.alive[op]:
                    continue  # removed by the hook while expanding this node
                child = view.successor(state, op)
                outcome.generated += 1
                if hook is not None and hook(self, node, op, child):
                    if self._stopped:
                        outcome.status = STOPPED
                        return outcome
                    continue
                if self._stopped:
                    outcome.status = STOPPED
                    return outcome
                child_g = g + view.cost(op)
                known = self.node_of.get(child)
                if known is not None:
                    if not best_first or child_g >= self.g[known] or not use_g:
                        continue
                    self.parent[known], self.op[known], self.g[known] = node, op, child_g
                    self.depth[known] = self.depth[node] + 1
                    closed.discard(known)
                    target = known
                else:
                    target = self._new_node(child, node, op, child_g)
                    if not best_first:
                        if view.is_goal(child):
                            outcome.status, outcome.plan = GOAL, self.plan_to(target)
                            return outcome
                        queue.append(target)
                        continue
                h = self.h(child)
                if h == math.inf:
                    continue
                counter += 1
                heapq.heappush(open_heap, (child_g + h if use_g else h, h, counter, target))
        return outcome


def plan_with(view: TaskView, algorithm: str, heuristic: str,
              max_expansions: int | None = None) -> SearchOutcome:
    """A plain search without hook (used by tests and the speed benchmark)."""
    return Search(view, algorithm, heuristic, max_expansions=max_expansions).run()


def trace(view: TaskView, plan: Sequence[int]) -> list[State]:
    """The states visited by a plan from the initial state (len(plan) + 1 of them)."""
    states = [view.init]
    for op in plan:
        states.append(view.successor(states[-1], op))
    return states
