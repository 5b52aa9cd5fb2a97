"""Improved table building for the online attack (our extension of Algorithm 1).

Algorithm 1 records the single best *up-front* wall per training maze and ranks windows by how
often they were best. The online attack, however, has to decide step by step whether the window
in front of the agent is worth a wall. So here we replay the attack's own situation on N training
mazes: at every step of the agent's walk we ask what walling the predicted next cell would do,
and record per window class (anchored on the agent's cell, i.e. oriented by the approach
direction) how often that wall lengthened the walk. The table keeps the classes whose empirical
success rate reaches a cut-off chosen on separate validation mazes to maximise the attack's
success for the budgets of interest.
"""
from __future__ import annotations

import random
from collections import defaultdict
from typing import Callable, Sequence

from .attack import run_online_attack
from .dstar_lite import DStarLite
from .grid import Grid, MazeError, random_maze
from .heuristics import cell_heuristic
from .search import bfs_distance
from .table import WindowTable
from .threats import Predictor, greedy_predictor, predict_informed
from .windows import anchored_ring_at, canonical, ring_at

CUTOFFS = (0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9)


def observe(grid: Grid, model_heuristic: str, predict: Predictor, anchored: bool, reflect: bool,
            trials: dict[str, list[int]]) -> None:
    """Add (trials, successes) per window along one unattacked walk of the modelled agent."""
    agent = DStarLite(grid, model_heuristic)
    base = int(agent.cost_to_go())
    w, h = grid.width, grid.height
    while agent.start != agent.goal:
        cell = predict(agent)
        if cell is not None and cell != agent.goal and not agent.walls[cell]:
            probe = bytearray(agent.walls)
            probe[cell] = 1
            d = bfs_distance(grid, agent.start, agent.goal, walls=probe)
            ok = d is None or agent.travelled_cost() + d > base
            ring = (anchored_ring_at(agent.walls, w, h, cell, agent.start) if anchored
                    else ring_at(agent.walls, w, h, cell))
            entry = trials[canonical(ring, reflect)]
            entry[0] += 1
            entry[1] += ok
        agent.step()


def _select(trials: dict[str, list[int]], cutoff: float, min_trials: int) -> dict[str, int]:
    return {k: v[1] for k, v in trials.items() if v[0] >= min_trials and v[1] >= cutoff * v[0]}


def build_online_table(mazes: int, size: int, density: float, model_heuristic: str,
                       predictor: str, seed: int = 0, anchored: bool = True, reflect: bool = False,
                       min_trials: int = 3, budgets: Sequence[int] = (1, 2), validation: int = 300,
                       progress: Callable[[int], None] | None = None) -> WindowTable:
    """``model_heuristic``: the heuristic the adversary assumes the agent uses (its own guess in
    the black-box case); ``predictor``: "informed" or a heuristic name for the argmin guess."""
    if mazes < 1 or validation < 0 or min_trials < 1:
        raise MazeError("mazes and min_trials must be >= 1, validation >= 0")
    predict = predict_informed if predictor == "informed" else greedy_predictor(cell_heuristic(predictor, size))
    trials: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for i in range(mazes):
        observe(random_maze(size, density, random.Random(f"table:{seed}:{size}:{i}")),
                model_heuristic, predict, anchored, reflect, trials)
        if progress:
            progress(1)
    val_agents = [DStarLite(random_maze(size, density, random.Random(f"validate:{seed}:{size}:{i}")),
                            model_heuristic) for i in range(validation)]
    best_cut, best_score = CUTOFFS[0], -1.0
    for cut in CUTOFFS if val_agents else ():
        table = WindowTable(_select(trials, cut, min_trials), reflect, anchored=anchored)
        score = sum(run_online_attack(a, predict, table, k).success for a in val_agents for k in budgets)
        if score > best_score:
            best_cut, best_score = cut, score
    chosen = _select(trials, best_cut, min_trials)
    params = {"algorithm": "online-replay", "mazes": mazes, "size": size, "density": density,
              "heuristic": model_heuristic, "predictor": predictor, "min_trials": min_trials,
              "cutoff": best_cut, "validation_mazes": validation, "budgets": list(budgets), "seed": seed,
              "distinct_windows_seen": len(trials)}
    stats = {k: {"trials": trials[k][0], "successes": trials[k][1]} for k in chosen}
    return WindowTable(chosen, reflect, params, anchored, stats)
