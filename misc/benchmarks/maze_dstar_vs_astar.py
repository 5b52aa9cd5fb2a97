#!/usr/bin/env python3
"""D* Lite repair after a new wall versus A* from scratch: node expansions and time.

For each random maze the agent walks its plan; at every step the cell in front of it is walled
(while the goal stays reachable, up to --walls times). After each wall we measure D* Lite's
incremental repair (on a clone, so it can be repeated; the clone's own time is subtracted) and an A* search from the agent's cell on
the changed map, each timed as the minimum of --repeat runs, and report the totals and the ratios
(A* / D* Lite, >1 means D* Lite wins).

    .venv/bin/python misc/benchmarks/maze_dstar_vs_astar.py --size 31 --mazes 200
"""
from __future__ import annotations

import argparse
import os
import random
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))

from maze_attack.dstar_lite import DStarLite  # noqa: E402
from maze_attack.grid import Grid, random_maze  # noqa: E402
from maze_attack.search import astar  # noqa: E402


def timed(action) -> float:
    """Seconds one call takes (the minimum over repeats filters out preemption by other jobs)."""
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=31)
    p.add_argument("--density", type=float, default=0.25)
    p.add_argument("--mazes", type=int, default=200)
    p.add_argument("--walls", type=int, default=5, help="walls per maze")
    p.add_argument("--heuristic", default="euclidean")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--repeat", type=int, default=3, help="time each repair/search this often, keep the minimum")
    a = p.parse_args()
    d_exp = a_exp = repairs = 0
    d_time = a_time = 0.0
    for i in range(a.mazes):
        grid = random_maze(a.size, a.density, random.Random(f"bench:{a.seed}:{a.size}:{i}"))
        agent = DStarLite(grid, a.heuristic)
        placed = 0
        while agent.start != agent.goal and placed < a.walls:
            cell = agent.next_cell()
            if cell != agent.goal:
                probe = agent.clone()
                probe.block(cell)
                if probe.cost_to_go() != float("inf"):
                    before = agent.expansions
                    clone_s = min(timed(agent.clone) for _ in range(a.repeat))
                    d_time += max(0.0, min(timed(lambda: agent.clone().block(cell))
                                           for _ in range(a.repeat)) - clone_s)
                    agent.block(cell)
                    d_exp += agent.expansions - before
                    changed = Grid(grid.width, grid.height, agent.walls)
                    changed.neighbours()
                    a_time += min(timed(lambda: astar(changed, agent.start, agent.goal, a.heuristic))
                                  for _ in range(a.repeat))
                    cost, expanded = astar(changed, agent.start, agent.goal, a.heuristic)
                    a_exp += expanded
                    assert cost == agent.cost_to_go(), (cost, agent.cost_to_go())
                    repairs += 1
                    placed += 1
            agent.step()
    print(f"{a.mazes} mazes {a.size}x{a.size} density {a.density}, {repairs} repairs after a new wall")
    print(f"expansions per repair: D* Lite {d_exp / repairs:.1f}, A* from scratch {a_exp / repairs:.1f}, "
          f"ratio A*/D* {a_exp / max(d_exp, 1):.2f}")
    print(f"time per repair: D* Lite {1e6 * d_time / repairs:.0f} us, A* {1e6 * a_time / repairs:.0f} us, "
          f"ratio A*/D* {a_time / d_time:.2f}")


if __name__ == "__main__":
    main()
