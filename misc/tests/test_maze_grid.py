import random

import pytest

from maze_attack.grid import Grid, MazeError, connected, neighbour_table, random_maze


def test_random_maze_is_seeded_and_connected():
    a = random_maze(15, 0.25, random.Random(3))
    b = random_maze(15, 0.25, random.Random(3))
    assert a == b
    assert sum(a.walls) == round(0.25 * 225)
    assert a.start != a.goal and connected(a, a.start, a.goal)


def test_neighbours_are_4_connected_in_fixed_order():
    nb = neighbour_table(3, 3)
    assert nb[4] == (1, 5, 7, 3)  # N, E, S, W
    assert nb[0] == (1, 3)


@pytest.mark.parametrize("start,goal", [((5, 0), (0, 0)), ((1, 1), (0, 0))])
def test_endpoints_off_map_or_on_wall_rejected(start, goal):
    g = Grid(3, 3, bytearray([0, 0, 0, 0, 1, 0, 0, 0, 0]))
    with pytest.raises(MazeError):
        g.set_endpoints(start, goal)


def test_unreachable_goal_rejected():
    g = Grid(3, 1, bytearray([0, 1, 0]), 0, 2)
    with pytest.raises(MazeError, match="unreachable"):
        g.validate()


def test_bad_density():
    with pytest.raises(MazeError):
        random_maze(15, 1.0, random.Random(0))
