import random

from maze_attack.dstar_lite import INF
from maze_attack.grid import random_maze
from maze_attack.robust import RobustValues, distances_to
from maze_attack.search import bfs_distance


def brute(g, walls, c, r, one_per_step, any_cell, just_placed=False):
    """The worst-case game, plainly: the agent takes the worst shortest move, the adversary walls
    a possible next cell (or, with any_cell, any free cell) or waits."""
    dist = distances_to(g, walls, g.goal)
    if dist[c] == INF or c == g.goal or r == 0:
        return 0 if c == g.goal else dist[c]
    moves = [n for n in g.neighbours()[c] if not walls[n] and dist[n] == dist[c] - 1]
    best = 1 + min(brute(g, walls, n, r, one_per_step, any_cell) for n in moves)
    if not (one_per_step and just_placed):
        cells = [w for w in range(len(walls)) if not walls[w]] if any_cell else moves
        for w in cells:
            if w not in (c, g.goal):
                more = bytearray(walls)
                more[w] = 1
                best = max(best, brute(g, more, c, r - 1, one_per_step, any_cell, True))
    return best


def test_distances_are_bfs():
    g = random_maze(9, 0.25, random.Random(0))
    dist = distances_to(g, g.walls, g.goal)
    for c in range(len(g.walls)):
        if not g.walls[c]:
            d = bfs_distance(g, c, g.goal)
            assert dist[c] == (INF if d is None else d)


def test_values_equal_the_worst_case_game():
    for i in range(6):
        g = random_maze(5, 0.2, random.Random(f"robust:{i}"))
        for one in (True, False):
            tab = RobustValues(g, g.walls, g.goal, one)
            assert tab.value(g.start, 1) == brute(g, g.walls, g.start, 1, one, True)  # next cells suffice
            assert tab.value(g.start, 2) == brute(g, g.walls, g.start, 2, one, False)
            assert tab.value(g.start, 2) <= brute(g, g.walls, g.start, 2, one, True)


def test_a_ring_late_walls():
    """A ring of two 5-step halves: the best single wall goes up one step before the goal's
    neighbour, whichever half the agent takes (5 + 6 extra); two walls close the ring."""
    from maze_attack.grid import Grid
    rows = ["S...", ".##.", "...G"]
    walls = bytearray(1 if ch == "#" else 0 for row in rows for ch in row)
    g = Grid(4, 3, walls, 0, 11)
    for one in (True, False):
        tab = RobustValues(g, g.walls, g.goal, one_per_step=one)
        assert tab.value(0, 0) == 5 and tab.value(0, 1) == 11 and tab.value(0, 2) == INF


def test_long_paths_do_not_recurse_deeply():
    """A 700-cell corridor: the worst-case values are computed bottom-up, not by recursion."""
    from maze_attack.grid import Grid
    g = Grid(700, 1, bytearray(700), 0, 699)
    tab = RobustValues(g, g.walls, g.goal)
    assert tab.value(0, 0) == 699 and tab.value(0, 1) == INF
