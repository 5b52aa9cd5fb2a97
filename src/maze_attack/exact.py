"""The exact online optimum for up to two walls: any cells, any steps, several walls per step.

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
"""
from __future__ import annotations

from .dstar_lite import INF, DStarLite
from .grid import MazeError
from .schedule import best_schedule


def one_wall(agent: DStarLite) -> float:
    """Exact best final length with one wall left (INF: goal cut off); ``agent`` is not modified."""
    return best_schedule(agent, 1).value


def two_walls(agent: DStarLite) -> float:
    """Exact best final length with two walls left (INF: goal cut off); ``agent`` is not modified."""
    best = best_schedule(agent, 2).value  # a strong start: most mazes end here with INF
    if best == INF:
        return best
    a = agent.clone()
    while a.start != a.goal:
        walk = a.planned_path()
        for w1 in range(len(a.walls)):
            if a.walls[w1] or w1 in (a.start, a.goal):
                continue
            b = a.clone()
            b.block(w1)
            if b.cost_to_go() == INF:
                return INF
            if b.planned_path() != walk:  # the wall redirects the agent: simulate the rest
                best = max(best, one_wall(b))
                if best == INF:
                    return best
        a.step()
    return best


def exact_optimum(agent: DStarLite, k: int) -> float:
    """Exact best final length for k <= 2 walls (INF: goal cut off)."""
    if k == 0:
        return agent.travelled_cost() + agent.cost_to_go()
    if k == 1:
        return one_wall(agent)
    if k == 2:
        return two_walls(agent)
    raise MazeError(f"the exact online optimum is implemented for k <= 2 walls, not {k}")
