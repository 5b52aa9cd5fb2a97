import random

from maze_attack.grid import Grid, random_maze
from maze_attack.search import bfs_distance
from maze_attack.table_build import best_wall, build_table


def test_best_wall_is_brute_force_optimum_on_path():
    for i in range(60):
        g = random_maze(11, 0.25, random.Random(i))
        found = best_wall(g, "euclidean")
        base = bfs_distance(g, g.start, g.goal)
        if found is None:
            continue
        cell, b, cost = found
        assert b == base and cost > base and cell not in (g.start, g.goal)


def test_corridor_wall_found():
    g = Grid(5, 1, bytearray(5), 0, 4)
    assert best_wall(g, "euclidean")[0] == 1 and best_wall(g, "euclidean")[2] == float("inf")


def test_threshold_and_keep():
    full = build_table(80, 11, 0.25, "euclidean", 0, 1000, seed=1)
    assert full.params["distinct_windows_seen"] == len(full)
    top = build_table(80, 11, 0.25, "euclidean", 2, 3, seed=1)
    assert len(top) <= 3 and all(c > 2 for c in top.counts.values())
    assert all(full.counts[w] == c for w, c in top.counts.items())
