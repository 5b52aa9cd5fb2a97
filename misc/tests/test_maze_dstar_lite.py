import random

import pytest

from maze_attack.dstar_lite import INF, DStarLite
from maze_attack.grid import Grid, MazeError, random_maze
from maze_attack.search import bfs_distance


def _fresh(agent: DStarLite, grid: Grid) -> int | None:
    return bfs_distance(Grid(grid.width, grid.height, agent.walls), agent.start, agent.goal)


@pytest.mark.parametrize("heuristic", ["euclidean", "manhattan"])
def test_cost_matches_bfs_after_every_wall(heuristic):
    checks = unreachable = 0
    for i in range(250):
        rng = random.Random(i)
        grid = random_maze(15, 0.25, rng)
        agent = DStarLite(grid, heuristic)
        assert agent.cost_to_go() == bfs_distance(grid, grid.start, grid.goal)
        while agent.start != agent.goal:
            if rng.random() < 0.5:  # often a wall right in front, sometimes anywhere
                cell = agent.next_cell()
            else:
                cell = rng.choice([c for c in range(len(agent.walls)) if not agent.walls[c]])
            if cell not in (agent.start, agent.goal):
                agent.block(cell)
                d = _fresh(agent, grid)
                checks += 1
                if d is None:
                    unreachable += 1
                    assert agent.cost_to_go() == INF and agent.next_cell() is None
                    assert agent.planned_path() is None
                    break
                assert agent.cost_to_go() == d
                assert len(agent.planned_path()) - 1 == d
            agent.step()
    assert checks > 1000 and unreachable > 20


def test_unblocking_repairs_too():
    for i in range(50):
        rng = random.Random(1000 + i)
        grid = random_maze(15, 0.3, rng)
        agent = DStarLite(grid)
        walls = [c for c in range(len(grid.walls)) if grid.walls[c]]
        for c in rng.sample(walls, 10):
            agent.update_cells([(c, False)])
            assert agent.cost_to_go() == _fresh(agent, grid)


def test_travel_is_optimal_without_changes():
    grid = random_maze(15, 0.25, random.Random(7))
    agent = DStarLite(grid)
    d = agent.cost_to_go()
    while agent.start != agent.goal:
        agent.step()
    assert agent.travelled_cost() == d


def test_repair_cheaper_than_initial_search_and_clone_independent():
    grid = random_maze(31, 0.25, random.Random(5))
    agent = DStarLite(grid)
    twin = agent.clone()
    before = agent.expansions
    agent.block(agent.next_cell())
    assert agent.expansions - before < before
    assert twin.walls != agent.walls and twin.cost_to_go() == bfs_distance(grid, grid.start, grid.goal)


def test_deterministic_tie_breaking():
    grid = Grid(5, 5, bytearray(25), 0, 24)
    paths = {tuple(DStarLite(grid).planned_path()) for _ in range(3)}
    assert len(paths) == 1


def test_refuses_wall_on_agent_or_goal():
    grid = Grid(3, 1, bytearray(3), 0, 2)
    agent = DStarLite(grid)
    with pytest.raises(MazeError):
        agent.block(2)


def test_move_to_resyncs_a_model():
    """An adversary moves its model to where the real agent went: the plan is then from there."""
    from maze_attack.search import bfs_distance
    for i in range(20):
        g = random_maze(13, 0.25, random.Random(f"move:{i}"))
        a = DStarLite(g, "manhattan")
        free = [c for c in range(len(g.walls)) if not g.walls[c] and c != g.goal]
        for cell in random.Random(i).sample(free, 5):
            a.move_to(cell, [g.start, cell])
            d = bfs_distance(g, cell, g.goal)
            assert a.cost_to_go() == (INF if d is None else d) and a.travelled_cost() == 1
            if d is not None:
                assert len(a.planned_path()) - 1 == d
