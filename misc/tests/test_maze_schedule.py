import random

from maze_attack.dstar_lite import INF, DStarLite
from maze_attack.grid import random_maze
from maze_attack.schedule import best_schedule


def enumerate_next_cell(a: DStarLite, k: int, one_per_step: bool, last_step: int = -1) -> float:
    """Every way to wall the next cell at chosen steps, simulated one by one (no BFS shortcut)."""
    if a.cost_to_go() == INF:
        return INF
    best = a.travelled_cost() + a.cost_to_go()
    if k == 0 or a.start == a.goal:
        return best
    nxt = a.next_cell()
    if nxt != a.goal and not (one_per_step and last_step == a.travelled_cost()):
        b = a.clone()
        b.block(nxt)
        best = max(best, enumerate_next_cell(b, k - 1, one_per_step, a.travelled_cost()))
    s = a.clone()
    s.step()
    return max(best, enumerate_next_cell(s, k, one_per_step, last_step))


def _replay(agent: DStarLite, walls) -> float:
    """Follow a schedule on a fresh clone: the value it promises must be what happens."""
    a = agent.clone()
    plan = list(walls)
    while a.start != a.goal:
        while plan and plan[0][0] == a.travelled_cost():
            a.block(plan.pop(0)[1])
        if a.cost_to_go() == INF:
            return INF
        a.step()
    assert not plan
    return a.travelled_cost()


def test_schedule_equals_enumeration_and_replays():
    for i in range(30):
        g = random_maze(8, 0.25, random.Random(f"schedule:{i}"))
        agent = DStarLite(g)
        for k in (0, 1, 2):
            for one in (False, True):
                s = best_schedule(agent, k, one)
                assert s.value == enumerate_next_cell(agent, k, one)
                assert _replay(agent, s.walls) == s.value and len(s.walls) <= k
                if one:
                    assert len({step for step, _ in s.walls}) == len(s.walls)
        assert agent.start == g.start and agent.walls == g.walls


def test_same_step_walls_help_somewhere():
    gaps = 0
    for i in range(60):
        agent = DStarLite(random_maze(11, 0.25, random.Random(f"schedule:{i}")))
        gaps += best_schedule(agent, 2).value > best_schedule(agent, 2, one_per_step=True).value
    assert gaps > 0


def test_pre_walls_replay_and_help_somewhere():
    from maze_attack.exact import exact_optimum
    gains = 0
    for i in range(60):
        agent = DStarLite(random_maze(11, 0.25, random.Random(f"schedule:{i}")))
        plain, pre = best_schedule(agent, 2, True), best_schedule(agent, 2, True, pre_walls=True)
        assert plain.value <= pre.value <= exact_optimum(agent, 2, one_per_step=True)
        assert _replay(agent, pre.walls) == pre.value
        assert len({step for step, _ in pre.walls}) == len(pre.walls)
        gains += pre.value > plain.value
    assert gains > 0
