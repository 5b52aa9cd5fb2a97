"""Distance heuristics on cell ids (agent and adversary both pick one by name)."""
from __future__ import annotations

import math
from typing import Callable

from .grid import MazeError

CellHeuristic = Callable[[int, int], float]
NAMES = ("euclidean", "manhattan")


def cell_heuristic(name: str, width: int) -> CellHeuristic:
    """Return h(a, b) on cell ids of a grid of the given width."""
    if name == "euclidean":
        def h(a: int, b: int) -> float:
            return math.hypot(a % width - b % width, a // width - b // width)
    elif name == "manhattan":
        def h(a: int, b: int) -> float:
            return abs(a % width - b % width) + abs(a // width - b // width)
    else:
        raise MazeError(f"unknown heuristic {name!r} (choose from {', '.join(NAMES)})")
    return h
