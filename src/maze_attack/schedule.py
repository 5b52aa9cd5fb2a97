"""The best steps at which to wall a deterministic agent's next cell, found by simulating it.

The agent (or the adversary's model of it) is a D* Lite clone, so a candidate wall's effect is
simulated exactly: the clone repairs its plan and walks on. The search tries every step of the
walk for the first wall and recurses on the repaired walk for the others. The last wall needs no
simulation: after it the agent walks a shortest path, so a BFS gives the final length.

Waiting is never worse than walling a cell the agent does not need: a wall that does not cut every
shortest path changes nothing for the last wall, and walling a cut cell when the agent stands just
before it beats walling it earlier (the agent has walked further in vain). This is why the next
cell at the best step is the exact online optimum for one wall (references.optimal_online).
"""
from __future__ import annotations

from dataclasses import dataclass

from .dstar_lite import INF, DStarLite
from .grid import Grid
from .search import bfs_distance, bfs_path


@dataclass(frozen=True)
class Schedule:
    """``value``: the walk's final length (INF: goal cut off); ``walls``: (step, cell) in order,
    where step is the agent's travelled cost when the wall goes up, just before it moves."""

    value: float
    walls: tuple[tuple[int, int], ...] = ()


def _grid_of(agent: DStarLite) -> Grid:
    return Grid(agent.width, len(agent.walls) // agent.width, agent.walls, agent.start, agent.goal)


def _pre_wall_pair(prev: DStarLite, a: DStarLite, nxt: int, walls: tuple[tuple[int, int], ...]) -> Schedule | None:
    """Two walls a step apart that act as one cut: w1 at step t - 1 where the agent's walk does not
    change, then its next cell at step t. One wall per step, yet what a same-step pair would do."""
    t = a.travelled_cost()
    probe = bytearray(a.walls)
    probe[nxt] = 1
    here = Grid(a.width, len(a.walls) // a.width, probe, a.start, a.goal)
    path = bfs_path(here, a.start, a.goal)
    if path is None:  # the next cell alone cuts the goal off: no pair needed
        return None
    scored = []
    for c in path[1:-1]:  # a wall that lengthens the walk must be on every shortest path
        d = bfs_distance(here, a.start, a.goal, (c,))
        if d is None or d > len(path) - 1:
            scored.append((INF if d is None else d, c))
    walk = prev.planned_path()
    for value, c in sorted(scored, reverse=True):
        if c == prev.start:
            continue
        b = prev.clone()
        b.block(c)
        if b.planned_path() == walk:
            return Schedule(t + value, walls + ((t - 1, c), (t, nxt)))
    return None


def best_schedule(agent: DStarLite, k: int, one_per_step: bool = False, pre_walls: bool = False) -> Schedule:
    """Exact best use of up to k "wall the next cell" actions against ``agent`` (not modified).

    Without ``one_per_step`` a wall may follow another at the same step (the agent's new next
    cell), as in the optimal-online reference; with it, walls need distinct steps, as in the
    paper's attack. With ``pre_walls`` (and one_per_step) the last two walls may also be a cell
    off the walk followed, a step later, by the next cell (_pre_wall_pair). Ties go to the earliest wall: for an adversary whose model may be wrong,
    acting now is safer.
    """
    grid = _grid_of(agent)

    def search(a: DStarLite, depth: int, walls: tuple[tuple[int, int], ...]) -> Schedule:
        best = Schedule(a.travelled_cost() + a.cost_to_go(), walls)
        if depth == 0:
            return best
        a, prev = a.clone(), None
        while a.start != a.goal:
            nxt = a.next_cell()
            if nxt is None:
                break
            if (pre_walls and one_per_step and depth == 2 and prev is not None and nxt != a.goal
                    and not (walls and walls[-1][0] >= prev.travelled_cost())):
                pair = _pre_wall_pair(prev, a, nxt, walls)
                if pair is not None and pair.value > best.value:
                    best = pair
                    if best.value == INF:
                        return best
            if nxt != a.goal and not (one_per_step and walls and walls[-1][0] == a.travelled_cost()):
                placed = walls + ((a.travelled_cost(), nxt),)
                if depth == 1:
                    probe = bytearray(a.walls)
                    probe[nxt] = 1
                    d = bfs_distance(grid, a.start, a.goal, walls=probe)
                    cand = Schedule(INF if d is None else a.travelled_cost() + d, placed)
                else:
                    b = a.clone()
                    b.block(nxt)
                    cand = Schedule(INF, placed) if b.cost_to_go() == INF else search(b, depth - 1, placed)
                if cand.value > best.value:
                    best = cand
                    if best.value == INF:
                        return best
            if pre_walls and one_per_step and depth == 2:
                prev = a.clone()
            a.step()
        return best

    return search(agent, k, ())
