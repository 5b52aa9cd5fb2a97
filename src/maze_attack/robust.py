"""Worst-case values when the adversary knows only that the agent walks shortest paths.

A black-box adversary cannot tell how the agent breaks ties between equally short moves. Here
every tie is decided against it: the value of a state is what the adversary can guarantee
whatever shortest move the agent takes. Its actions are those of the lookahead attack, walls
on a cell the agent may step into next (a wall elsewhere cannot lengthen the walk now).

Values are remaining lengths from a cell, with the walls fixed until the next wall goes up, so
a table per wall set serves every cell the agent may reach; INF means the goal is cut off.
"""
from __future__ import annotations

from collections import deque

from .dstar_lite import INF
from .grid import Grid


def distances_to(grid: Grid, walls: bytearray, goal: int) -> list[float]:
    """BFS distance of every cell to ``goal`` (INF where cut off)."""
    nbrs = grid.neighbours()
    dist = [INF] * len(walls)
    dist[goal] = 0
    queue = deque((goal,))
    while queue:
        u = queue.popleft()
        for v in nbrs[u]:
            if not walls[v] and dist[v] == INF:
                dist[v] = dist[u] + 1
                queue.append(v)
    return dist


class RobustValues:
    """Guaranteed remaining length from each cell with r walls left, for one wall set."""

    def __init__(self, grid: Grid, walls: bytearray, goal: int, one_per_step: bool = True,
                 cache: dict | None = None) -> None:
        self.grid, self.walls, self.goal, self.one_per_step = grid, walls, goal, one_per_step
        self.nbrs = grid.neighbours()
        self.dist = distances_to(grid, walls, goal)
        self.memo: dict[tuple[int, int], float] = {}
        self.cache = {} if cache is None else cache  # wall set -> RobustValues, shared by children

    def moves(self, c: int) -> list[int]:
        d = self.dist[c] - 1
        return [n for n in self.nbrs[c] if not self.walls[n] and self.dist[n] == d]

    def after_wall(self, w: int) -> "RobustValues":
        walls = bytearray(self.walls)
        walls[w] = 1
        return robust_values(self.grid, walls, self.goal, self.one_per_step, self.cache)

    def wall_now(self, c: int, w: int, r: int) -> float:
        """Wall w (a possible next cell) with the agent on c and r walls left, then play on."""
        child = self.after_wall(w)
        if child.dist[c] == INF:
            return INF
        if r == 1 or not self.one_per_step:
            return child.value(c, r - 1)
        return 1 + min(child.value(n, r - 1) for n in child.moves(c))

    def wait(self, c: int, r: int) -> float:
        return 1 + min(self.value(n, r) for n in self.moves(c))

    def value(self, c: int, r: int) -> float:
        """Guaranteed remaining length from c (the agent about to move) with r walls left."""
        if c == self.goal or self.dist[c] == INF:
            return self.dist[c] if c != self.goal else 0
        if r == 0:
            return self.dist[c]
        if (c, r) not in self.memo:
            # Bottom-up over the cells the agent may reach (nearest to the goal first), so the
            # recursion is only as deep as the walls left, whatever the path length.
            todo, stack = {c}, [c]
            while stack:
                for n in self.moves(stack.pop()):
                    if n != self.goal and n not in todo and (n, r) not in self.memo:
                        todo.add(n)
                        stack.append(n)
            for u in sorted(todo, key=self.dist.__getitem__):
                best = self.wait(u, r)
                for w in self.moves(u):
                    if w != self.goal and best != INF:
                        best = max(best, self.wall_now(u, w, r))
                self.memo[u, r] = best
        return self.memo[c, r]


def robust_values(grid: Grid, walls: bytearray, goal: int, one_per_step: bool, cache: dict) -> RobustValues:
    """The table for this wall set, from ``cache`` when an earlier one has built it."""
    key = bytes(walls)
    if key not in cache:
        cache[key] = RobustValues(grid, bytearray(walls), goal, one_per_step, cache)
    return cache[key]
