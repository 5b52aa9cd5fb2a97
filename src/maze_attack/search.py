"""Reference searches from scratch: BFS (exact distances, used by the references and tests)
and A* (the baseline D* Lite is benchmarked against)."""
from __future__ import annotations

import heapq
from collections import deque
from typing import Iterable

from .grid import Grid
from .heuristics import cell_heuristic


def _walls_with(grid: Grid, extra: Iterable[int]) -> bytearray:
    walls = bytearray(grid.walls)
    for c in extra:
        walls[c] = 1
    return walls


def bfs_distance(grid: Grid, source: int, target: int, extra: Iterable[int] = (),
                 walls: bytearray | None = None) -> int | None:
    """Shortest path length with ``extra`` cells blocked, or None if unreachable.

    Bidirectional, level by level, always growing the smaller frontier: the references call
    this hundreds of thousands of times, and meeting in the middle visits far fewer cells.
    """
    seen = _walls_with(grid, extra) if walls is None else bytearray(walls)
    if seen[source] or seen[target]:
        return None
    if source == target:
        return 0
    nbrs = grid.neighbours()
    # seen: 0 unvisited, 1 wall, 2 reached from source, 3 reached from target
    seen[source], seen[target] = 2, 3
    fronts, depth = [[source], [target]], 0
    while fronts[0] and fronts[1]:
        side = 0 if len(fronts[0]) <= len(fronts[1]) else 1
        mine, other = (2, 3) if side == 0 else (3, 2)
        nxt = []
        for u in fronts[side]:
            for v in nbrs[u]:
                m = seen[v]
                if m == 0:
                    seen[v] = mine
                    nxt.append(v)
                elif m == other:
                    return depth + 1
        fronts[side] = nxt
        depth += 1
    return None


def bfs_path(grid: Grid, source: int, target: int, extra: Iterable[int] = ()) -> list[int] | None:
    """One shortest path (source..target inclusive) with ``extra`` cells blocked, or None."""
    walls = _walls_with(grid, extra)
    if walls[source] or walls[target]:
        return None
    nbrs = grid.neighbours()
    parent = {source: source}
    queue = deque((source,))
    while queue:
        u = queue.popleft()
        if u == target:
            path = [u]
            while u != source:
                u = parent[u]
                path.append(u)
            return path[::-1]
        for v in nbrs[u]:
            if v not in parent and not walls[v]:
                parent[v] = u
                queue.append(v)
    return None


def astar(grid: Grid, source: int, target: int, heuristic: str = "euclidean",
          walls: bytearray | None = None) -> tuple[int | None, int]:
    """A* from scratch; returns (cost or None, number of expanded nodes)."""
    walls = grid.walls if walls is None else walls
    h = cell_heuristic(heuristic, grid.width)
    nbrs = grid.neighbours()
    g = {source: 0}
    heap = [(h(source, target), 0, source)]  # ties: deeper node first
    closed: set[int] = set()
    while heap:
        _, neg_g, u = heapq.heappop(heap)
        gu = -neg_g
        if u in closed:
            continue
        closed.add(u)
        if u == target:
            return gu, len(closed)
        for v in nbrs[u]:
            if walls[v] or v in closed:
                continue
            gv = gu + 1
            if gv < g.get(v, gv + 1):
                g[v] = gv
                heapq.heappush(heap, (gv + h(v, target), -gv, v))
    return None, len(closed)
