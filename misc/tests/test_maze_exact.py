import random

from maze_attack.dstar_lite import INF, DStarLite
from maze_attack.exact import exact_optimum
from maze_attack.grid import MazeError, random_maze
from maze_attack.references import optimal_online, optimal_upfront
from maze_attack.schedule import best_schedule

import pytest


def brute(a: DStarLite, walls_left: int) -> float:
    """The full game tree: before each move, wall any free cell (again and again) or move on."""
    if a.cost_to_go() == INF:
        return INF
    best = a.travelled_cost() + a.cost_to_go()
    if walls_left == 0 or a.start == a.goal:
        return best
    for w in range(len(a.walls)):
        if not a.walls[w] and w not in (a.start, a.goal):
            b = a.clone()
            b.block(w)
            best = max(best, brute(b, walls_left - 1))
    s = a.clone()
    s.step()
    return max(best, brute(s, walls_left))


def _mazes(n, size, density=0.25):
    return [random_maze(size, density, random.Random(f"exact:{size}:{i}")) for i in range(n)]


# Open 7x4 mazes where two walls need more than next cells at chosen steps (found by search).
HARD = [random_maze(7, 0.1, random.Random(f"exact-open:7:{i}"), height=4) for i in (403, 507, 599)]


def test_one_and_two_walls_equal_the_full_game_tree():
    for g in _mazes(10, 5) + _mazes(4, 6, 0.3) + HARD:
        agent = DStarLite(g)
        for k in (0, 1, 2):
            assert exact_optimum(agent, k) == brute(agent, k), (g, k)
        assert agent.start == g.start and agent.walls == g.walls  # not modified


def test_hard_mazes_beat_next_cell_walls():
    for g in HARD:
        agent = DStarLite(g)
        assert exact_optimum(agent, 2) > best_schedule(agent, 2).value


def test_bounds_both_references():
    for g in _mazes(30, 9):
        agent = DStarLite(g)
        for k in (1, 2):
            best = exact_optimum(agent, k)
            for ref in (optimal_online(agent, k), optimal_upfront(g, k)):
                assert best >= (INF if ref.cost is None else ref.cost)


def test_more_walls_refused():
    with pytest.raises(MazeError):
        exact_optimum(DStarLite(_mazes(1, 5)[0]), 3)
