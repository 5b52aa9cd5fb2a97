import random

from maze_attack.grid import Grid, random_maze
from maze_attack.search import astar, bfs_distance, bfs_path


def test_bfs_and_astar_agree():
    for i in range(100):
        g = random_maze(15, 0.25, random.Random(i))
        d = bfs_distance(g, g.start, g.goal)
        path = bfs_path(g, g.start, g.goal)
        assert len(path) - 1 == d and path[0] == g.start and path[-1] == g.goal
        for h in ("euclidean", "manhattan"):
            assert astar(g, g.start, g.goal, h)[0] == d


def test_extra_walls_and_unreachable():
    g = Grid(3, 1, bytearray(3), 0, 2)
    assert bfs_distance(g, 0, 2) == 2
    assert bfs_distance(g, 0, 2, (1,)) is None
    assert bfs_path(g, 0, 2, (1,)) is None
    assert astar(g, 0, 2, walls=bytearray([0, 1, 0]))[0] is None
