"""Reference attacks that bracket the window attack: random walls and the brute-force optimum.

* random           - k walls on uniformly random free cells (not start/goal), placed up front.
* optimal-upfront  - the k walls, placed before the agent starts, that maximise its path. Exact:
                     any wall set that lengthens the shortest path hits every shortest path, so
                     the first wall can be searched on one shortest path, the next on one
                     shortest path of the rest, and so on (O(L^k) BFS instead of O(cells^k)).
* optimal-online   - the best choice of steps at which to wall the agent's actual next cell
                     (the action space of the informed attack). For k=1 it is the true online
                     optimum: walling a path cell later never helps the agent.
Unreachable goal ranks above any finite cost.
"""
from __future__ import annotations

import random

from .attack import AttackResult
from .dstar_lite import INF, DStarLite
from .grid import Grid
from .schedule import best_schedule
from .search import bfs_distance, bfs_path


def random_walls(grid: Grid, k: int, rng: random.Random) -> AttackResult:
    initial = bfs_distance(grid, grid.start, grid.goal)
    free = [c for c in range(len(grid.walls)) if not grid.walls[c] and c not in (grid.start, grid.goal)]
    walls = rng.sample(free, min(k, len(free)))
    return AttackResult(initial, bfs_distance(grid, grid.start, grid.goal, walls), walls)


def optimal_upfront(grid: Grid, k: int) -> AttackResult:
    initial = bfs_distance(grid, grid.start, grid.goal)

    def best(extra: tuple[int, ...], depth: int) -> tuple[float, tuple[int, ...]]:
        if depth == 0:  # only the length is needed: the faster bidirectional search
            d = bfs_distance(grid, grid.start, grid.goal, extra)
            return (INF if d is None else d), extra
        path = bfs_path(grid, grid.start, grid.goal, extra)
        if path is None:
            return INF, extra
        result: tuple[float, tuple[int, ...]] = (len(path) - 1, extra)
        for c in path[1:-1]:
            cand = best(extra + (c,), depth - 1)
            if cand[0] > result[0]:
                result = cand
                if cand[0] == INF:
                    break
        return result

    cost, walls = best((), k)
    return AttackResult(initial, None if cost == INF else int(cost), list(walls))


def optimal_online(agent: DStarLite, k: int) -> AttackResult:
    schedule = best_schedule(agent, k)
    cost = schedule.value
    return AttackResult(int(agent.cost_to_go()), None if cost == INF else int(cost),
                        [cell for _, cell in schedule.walls])
