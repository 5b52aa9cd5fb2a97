import itertools
import random

from maze_attack.dstar_lite import DStarLite
from maze_attack.grid import random_maze
from maze_attack.references import optimal_online, optimal_upfront, random_walls
from maze_attack.search import bfs_distance

INF = float("inf")


def _cost(r):
    return INF if r.cost is None else r.cost


def test_upfront_optimum_equals_exhaustive_search():
    for i in range(25):
        g = random_maze(7, 0.25, random.Random(i))
        cells = [c for c in range(49) if not g.walls[c] and c not in (g.start, g.goal)]
        for k in (1, 2):
            brute = max(INF if (d := bfs_distance(g, g.start, g.goal, w)) is None else d
                        for w in itertools.combinations(cells, k))
            assert _cost(optimal_upfront(g, k)) == brute


def test_online_at_least_as_strong_for_one_wall():
    for i in range(40):
        g = random_maze(11, 0.25, random.Random(i))
        agent = DStarLite(g)
        assert _cost(optimal_online(agent, 1)) >= _cost(optimal_upfront(g, 1))
        assert _cost(optimal_online(agent, 2)) >= _cost(optimal_online(agent, 1))


def test_random_walls_valid():
    g = random_maze(15, 0.25, random.Random(3))
    r = random_walls(g, 2, random.Random(0))
    assert len(r.walls) == 2 and not set(r.walls) & {g.start, g.goal}
    assert all(not g.walls[c] for c in r.walls)
