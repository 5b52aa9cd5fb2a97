"""Algorithm 1 for mazes: brute-force the best wall on small random mazes, tabulate its window.

Appendix C presets: informed / agent-heuristic use threshold 0, keep 231, Euclidean;
black-box uses threshold 10, keep 45, Manhattan (the adversary's own D* Lite heuristic).
"""
from __future__ import annotations

import random
from collections import Counter
from typing import Callable

from .dstar_lite import DStarLite
from .grid import Grid, MazeError, random_maze
from .search import bfs_distance
from .table import WindowTable
from .windows import canonical, ring_at

PRESETS: dict[str, dict] = {
    "euclidean-t0-k231": {"heuristic": "euclidean", "threshold": 0, "keep": 231},
    "manhattan-t10-k45": {"heuristic": "manhattan", "threshold": 10, "keep": 45},
}


def best_wall(grid: Grid, heuristic: str) -> tuple[int, int, float] | None:
    """(cell, base cost, attacked cost) of the most adversarial single wall on the planned path.

    The adversary plans with its own D* Lite (its heuristic decides which of several equally
    short paths it looks at), then re-plans with a wall on each path cell but start and goal.
    Unreachable counts as the largest cost; ties go to the cell nearest the start.
    """
    path = DStarLite(grid, heuristic).planned_path()
    if path is None:
        return None
    base = len(path) - 1
    best_cell, best_cost = -1, float(base)
    for c in path[1:-1]:
        d = bfs_distance(grid, grid.start, grid.goal, (c,))
        cost = float("inf") if d is None else float(d)
        if cost > best_cost:
            best_cell, best_cost = c, cost
            if d is None:
                break
    return None if best_cell < 0 else (best_cell, base, best_cost)


def build_table(mazes: int, size: int, density: float, heuristic: str, threshold: int, keep: int,
                seed: int = 0, reflect: bool = False,
                progress: Callable[[int], None] | None = None) -> WindowTable:
    """Count canonical windows around the best walls, keep those seen more than ``threshold``
    times, and of those the ``keep`` most frequent."""
    if mazes < 1 or keep < 0 or threshold < 0:
        raise MazeError("mazes must be >= 1, keep and threshold >= 0")
    counts: Counter[str] = Counter()
    for i in range(mazes):
        grid = random_maze(size, density, random.Random(f"table:{seed}:{size}:{i}"))
        found = best_wall(grid, heuristic)
        if found is not None:
            counts[canonical(ring_at(grid.walls, grid.width, grid.height, found[0]), reflect)] += 1
        if progress:
            progress(1)
    ranked = sorted((kv for kv in counts.items() if kv[1] > threshold), key=lambda kv: (-kv[1], kv[0]))
    params = {"algorithm": "paper-algorithm-1", "mazes": mazes, "size": size, "density": density,
              "heuristic": heuristic, "threshold": threshold, "keep": keep, "seed": seed,
              "distinct_windows_seen": len(counts), "adversarial_mazes": sum(counts.values())}
    return WindowTable(dict(ranked[:keep]), reflect, params)
