import random

from maze_attack.dstar_lite import INF, DStarLite
from maze_attack.exact import exact_optimum
from maze_attack.grid import MazeError, random_maze
from maze_attack.references import optimal_online, optimal_upfront
from maze_attack.schedule import best_schedule

import pytest


def brute(a: DStarLite, walls_left: int, one_per_step: bool = False, placed: bool = False) -> float:
    """The full game tree: before each move, wall any free cell (again and again, or once with
    one_per_step) or move on."""
    if a.cost_to_go() == INF:
        return INF
    best = a.travelled_cost() + a.cost_to_go()
    if walls_left == 0 or a.start == a.goal:
        return best
    if not (one_per_step and placed):
        for w in range(len(a.walls)):
            if not a.walls[w] and w not in (a.start, a.goal):
                b = a.clone()
                b.block(w)
                best = max(best, brute(b, walls_left - 1, one_per_step, True))
    s = a.clone()
    s.step()
    return max(best, brute(s, walls_left, one_per_step))


def _mazes(n, size, density=0.25):
    return [random_maze(size, density, random.Random(f"exact:{size}:{i}")) for i in range(n)]


# Open 7x4 mazes where two walls need more than next cells at chosen steps (found by search).
HARD = [random_maze(7, 0.1, random.Random(f"exact-open:7:{i}"), height=4) for i in (403, 507, 599)]


def test_one_and_two_walls_equal_the_full_game_tree():
    for g in _mazes(10, 5) + _mazes(4, 6, 0.3) + HARD:
        agent = DStarLite(g)
        for k in (0, 1, 2):
            for one in (False, True):
                assert exact_optimum(agent, k, one) == brute(agent, k, one), (g, k, one)
        assert agent.start == g.start and agent.walls == g.walls  # not modified


# 5x5 mazes where one wall per step is weaker than several (the start is two steps from the goal).
ONE_PER_STEP = [random_maze(5, 0.2, random.Random(f"exact-one:5x5:{i}"), height=5) for i in (20, 30, 42)]


def test_one_per_step_equals_its_game_tree_without_the_schedule_shortcut(monkeypatch):
    """The first schedule only speeds the search up; without it the enumeration alone must be exact."""
    import maze_attack.exact as exact
    from maze_attack.schedule import Schedule
    real = exact.best_schedule

    def only_one_wall(a, k, *args, **kw):
        return real(a, k, *args, **kw) if k < 2 else Schedule(a.travelled_cost() + a.cost_to_go())
    for g in HARD + ONE_PER_STEP + _mazes(6, 5):
        agent = DStarLite(g)
        for one in (False, True):
            full = brute(agent, 2, one)
            assert exact_optimum(agent, 2, one) == full
            monkeypatch.setattr(exact, "best_schedule", only_one_wall)
            assert exact_optimum(agent, 2, one) == full
            monkeypatch.setattr(exact, "best_schedule", real)
    assert all(exact_optimum(DStarLite(g), 2, True) < exact_optimum(DStarLite(g), 2) for g in ONE_PER_STEP)


def test_quiet_then_next_searches_one_path():
    from maze_attack.exact import _quiet_then_next
    from maze_attack.search import bfs_distance
    for g in _mazes(20, 9):
        a = DStarLite(g)
        nxt = a.next_cell()
        if nxt == g.goal:
            continue
        quiet = {c for c in range(len(g.walls)) if not g.walls[c] and c not in (g.start, g.goal, nxt)}
        plain = [bfs_distance(g, g.start, g.goal, (nxt, c)) for c in quiet] + [bfs_distance(g, g.start, g.goal, (nxt,))]
        assert _quiet_then_next(g, a, quiet) == max(INF if d is None else d for d in plain)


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
