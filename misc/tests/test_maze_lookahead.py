import random

from maze_attack.dstar_lite import DStarLite
from maze_attack.exact import exact_optimum
from maze_attack.grid import Grid, random_maze
from maze_attack.lookahead import agent_model, run_lookahead_attack
from maze_attack.schedule import best_schedule
from maze_attack.search import bfs_distance
from maze_attack.threats import THREATS

INF = float("inf")


def _cost(r):
    return INF if r.cost is None else r.cost


def test_corridor_is_cut():
    g = Grid(5, 1, bytearray(5), 0, 4)
    for t in THREATS.values():
        r = run_lookahead_attack(DStarLite(g), t, 1)
        assert r.cost is None and r.success and len(r.walls) == 1


def test_exact_models_reach_the_schedule_optimum():
    """informed reads the plan, agent-heuristic simulates the same D* Lite: both get the optimum."""
    for i in range(40):
        agent = DStarLite(random_maze(11, 0.25, random.Random(f"lookahead:{i}")))
        for k in (1, 2):
            for one in (True, False):
                best = best_schedule(agent, k, one, pre_walls=True).value
                for name in ("informed", "agent-heuristic"):
                    assert _cost(run_lookahead_attack(agent, THREATS[name], k, one)) == best


def test_blackbox_valid_and_never_above_optimum():
    for i in range(60):
        g = random_maze(13, 0.25, random.Random(f"lookahead:{i}"))
        agent = DStarLite(g)
        r = run_lookahead_attack(agent, THREATS["blackbox"], 2, track_predictions=True)
        assert len(r.walls) <= 2 and not set(r.walls) & {g.goal} and r.correct_predictions <= r.predictions
        assert _cost(r) <= exact_optimum(agent, 2)
        for a, b in zip(r.path, r.path[1:]):
            assert abs(a - b) in (1, 13)
        assert r.path[-1] not in r.walls  # walls may go behind the agent, never under it
        if r.cost is not None:
            assert r.path[-1] == g.goal and len(r.path) - 1 == r.cost
        assert agent.start == g.start and agent.walls == g.walls


def test_no_budget_no_change():
    g = random_maze(15, 0.25, random.Random(1))
    for t in THREATS.values():
        r = run_lookahead_attack(DStarLite(g), t, 0)
        assert r.walls == [] and r.cost == bfs_distance(g, g.start, g.goal)


def test_models():
    g = random_maze(9, 0.25, random.Random(2))
    agent = DStarLite(g)
    assert agent_model(agent, THREATS["informed"]) is None
    assert agent_model(agent, THREATS["agent-heuristic"]).heuristic == "euclidean"
    assert agent_model(agent, THREATS["blackbox"]).heuristic == "manhattan"


def test_blackbox_keeps_what_the_worst_case_guarantees():
    """When every tie-breaking still lets two walls lengthen the walk, the guarded black-box
    attack succeeds, against agents with either heuristic; unguarded it sometimes does not."""
    from maze_attack.robust import RobustValues
    guaranteed = lost = 0
    for i in range(80):
        g = random_maze(11, 0.25, random.Random(f"guard:{i}"))
        if RobustValues(g, g.walls, g.goal).value(g.start, 2) > bfs_distance(g, g.start, g.goal):
            guaranteed += 1
            for h in ("euclidean", "manhattan"):
                assert run_lookahead_attack(DStarLite(g, h), THREATS["blackbox"], 2).success
            lost += not run_lookahead_attack(DStarLite(g), THREATS["blackbox"], 2, guard=False).success
    assert guaranteed > 40 and lost > 0
