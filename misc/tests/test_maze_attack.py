import random

from maze_attack.attack import run_online_attack
from maze_attack.dstar_lite import DStarLite
from maze_attack.grid import Grid, random_maze
from maze_attack.search import bfs_distance
from maze_attack.table import WindowTable
from maze_attack.threats import THREATS, predict_informed


def test_corridor_attack_cuts_goal():
    g = Grid(5, 1, bytearray(5), 0, 4)
    r = run_online_attack(DStarLite(g), predict_informed, None, 1)
    assert r.cost is None and r.success and r.walls == [1]


def test_no_budget_no_change_and_agent_not_mutated():
    g = random_maze(15, 0.25, random.Random(1))
    agent = DStarLite(g)
    r = run_online_attack(agent, predict_informed, None, 0)
    assert r.cost == r.initial_cost == bfs_distance(g, g.start, g.goal) and not r.success
    r2 = run_online_attack(agent, predict_informed, None, 2)
    assert agent.start == g.start and agent.walls == g.walls and len(r2.walls) <= 2


def test_walls_never_on_goal_or_agent_and_path_valid():
    for i in range(100):
        g = random_maze(15, 0.25, random.Random(i))
        for t in THREATS.values():
            r = run_online_attack(DStarLite(g), t.predictor("euclidean", 15), None, 2)
            assert g.goal not in r.walls
            for a, b in zip(r.path, r.path[1:]):
                assert abs(a - b) in (1, 15)
            assert not set(r.path[-3:]) & set(r.walls)
            if r.cost is not None:
                assert r.path[-1] == g.goal and len(r.path) - 1 == r.cost


def test_empty_table_never_attacks():
    g = random_maze(15, 0.25, random.Random(2))
    r = run_online_attack(DStarLite(g), predict_informed, WindowTable({}), 2)
    assert r.walls == [] and not r.success
