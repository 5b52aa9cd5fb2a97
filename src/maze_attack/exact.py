"""The exact online optimum for up to two walls: any cells, any steps, several walls per step
(or, with one_per_step, at most one before each move).

This is the strongest adversary of all: it knows the agent (a deterministic D* Lite) and may, before
any move, wall any free cells but the agent's and the goal's. It bounds every attack variant and
both references (optimal-upfront places its walls at step 0, optimal-online walls next cells).

Why the search below is exhaustive (misc/tests/test_maze_exact.py checks it against a full game
tree on small mazes):

* Last wall (``one_wall``). With no more walls to come, the agent walks a shortest path, so walling
  w at step j ends at j + d(p_j) with w blocked. If w does not cut every shortest path from p_j,
  nothing changes. If it does, the walk (a shortest path) reaches w at some step i + 1 > j, and
  walling w at step i, when it is the next cell, ends at least as late. So "the next cell at the best
  step" (schedule.best_schedule with k = 1) is optimal.
* First wall w1 at step t (``two_walls``). Either it changes the agent's planned walk, and the search
  simulates it and adds the best last wall; or it does not, and then the walk up to the second wall's
  step j is the same as without w1, and (last-wall argument) that wall can be the next cell n_j. The
  same two walls, n_j first and w1 at once after it, end at the same length; n_j is on the walk, so
  it changes it, and that order is searched. (Up-front pairs are the case t = j = 0.)
* With one wall per step the agent moves between the two walls. A redirecting w1 is simulated
  with that move. A quiet w1 (the walk stays the same) can no longer follow n_j at step j. So for
  each j the search tries every cell that was quiet at an earlier step, together with n_j. Only
  cells on every shortest path left after n_j can lengthen the walk, so one such path is searched.
"""
from __future__ import annotations

from .dstar_lite import INF, DStarLite
from .grid import Grid, MazeError
from .schedule import best_schedule
from .search import bfs_distance, bfs_path


def one_wall(agent: DStarLite) -> float:
    """Exact best final length with one wall left (INF: goal cut off); ``agent`` is not modified."""
    return best_schedule(agent, 1).value


def two_walls(agent: DStarLite, one_per_step: bool = False) -> float:
    """Exact best final length with two walls left (INF: goal cut off); ``agent`` is not modified."""
    best = best_schedule(agent, 2, one_per_step, pre_walls=True).value  # most mazes end here, INF
    if best == INF:
        return best
    grid = Grid(agent.width, len(agent.walls) // agent.width, agent.walls, agent.start, agent.goal)
    quiet: set[int] = set()  # cells that, walled at an earlier step, leave the walk as it was
    a = agent.clone()
    while a.start != a.goal:
        if one_per_step and quiet:
            best = max(best, _quiet_then_next(grid, a, quiet))
            if best == INF:
                return best
        walk = a.planned_path()
        for w1 in range(len(a.walls)):
            if a.walls[w1] or w1 in (a.start, a.goal):
                continue
            b = a.clone()
            b.block(w1)
            if b.cost_to_go() == INF:
                return INF
            if b.planned_path() == walk:
                quiet.add(w1)
                continue
            if one_per_step:  # the agent answers the wall before the next one may go up
                b.step()
            best = max(best, one_wall(b))  # the wall redirects the agent: simulate the rest
            if best == INF:
                return best
        a.step()
    return best


def _quiet_then_next(grid: Grid, a: DStarLite, quiet: set[int]) -> float:
    """Best end with a quiet wall already up and the next cell walled now: only a quiet cell on
    every shortest path left after the next cell's wall can lengthen the walk."""
    nxt = a.next_cell()
    if nxt is None or nxt == a.goal:
        return a.travelled_cost() + a.cost_to_go()
    probe = bytearray(a.walls)
    probe[nxt] = 1
    here = Grid(grid.width, grid.height, probe, a.start, a.goal)
    path = bfs_path(here, a.start, a.goal)
    if path is None:
        return INF
    best = a.travelled_cost() + len(path) - 1
    for c in path[1:-1]:
        if c in quiet:
            d = bfs_distance(here, a.start, a.goal, (c,))
            best = max(best, INF if d is None else a.travelled_cost() + d)
    return best


def exact_optimum(agent: DStarLite, k: int, one_per_step: bool = False) -> float:
    """Exact best final length for k <= 2 walls (INF: goal cut off); ``one_per_step``: at most
    one new wall before each move, the lookahead attack's rule."""
    if k == 0:
        return agent.travelled_cost() + agent.cost_to_go()
    if k == 1:
        return one_wall(agent)
    if k == 2:
        return two_walls(agent, one_per_step)
    raise MazeError(f"the exact online optimum is implemented for k <= 2 walls, not {k}")
