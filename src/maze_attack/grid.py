"""Grid world: 4-connected unit-cost mazes stored as a flat wall array.

Cells are plain ints (``y * width + x``) because the attack and the references run
hundreds of thousands of searches per experiment; tuples and objects would be too slow.
"""
from __future__ import annotations

import random
from collections import deque
from dataclasses import dataclass
from functools import lru_cache

FREE, WALL = 0, 1
# Fixed neighbour order (north, east, south, west): the source of all deterministic tie-breaking.
DIRECTIONS: tuple[tuple[int, int], ...] = ((0, -1), (1, 0), (0, 1), (-1, 0))


class MazeError(ValueError):
    """Bad maze parameters or option values; the CLI prints one line, FD's driver input error (36)."""


class MazeFileError(MazeError):
    """A map, scenario or table file that cannot be read, or a map or scenario that cannot be used:
    an input error, which the CLI reports as FD's translator input error (31), as for PDDL."""


@lru_cache(maxsize=32)
def neighbour_table(width: int, height: int) -> tuple[tuple[int, ...], ...]:
    """In-bounds neighbours of every cell, in DIRECTIONS order (shared by all searches)."""
    table = []
    for y in range(height):
        for x in range(width):
            table.append(tuple((y + dy) * width + x + dx for dx, dy in DIRECTIONS
                               if 0 <= x + dx < width and 0 <= y + dy < height))
    return tuple(table)


@dataclass
class Grid:
    """A maze with a start and a goal; ``walls[c]`` is 1 for a blocked cell."""

    width: int
    height: int
    walls: bytearray
    start: int = -1
    goal: int = -1

    def cell(self, x: int, y: int) -> int:
        return y * self.width + x

    def xy(self, cell: int) -> tuple[int, int]:
        return cell % self.width, cell // self.width

    def in_bounds(self, x: int, y: int) -> bool:
        return 0 <= x < self.width and 0 <= y < self.height

    def neighbours(self) -> tuple[tuple[int, ...], ...]:
        return neighbour_table(self.width, self.height)

    def copy(self) -> "Grid":
        return Grid(self.width, self.height, bytearray(self.walls), self.start, self.goal)

    def set_endpoints(self, start: tuple[int, int], goal: tuple[int, int]) -> None:
        """Set start/goal from coordinates, rejecting cells off the map or on a wall."""
        cells = []
        for name, (x, y) in (("start", start), ("goal", goal)):
            if not self.in_bounds(x, y):
                raise MazeError(f"{name} ({x},{y}) is off the {self.width}x{self.height} map")
            if self.walls[self.cell(x, y)]:
                raise MazeError(f"{name} ({x},{y}) is on a wall")
            cells.append(self.cell(x, y))
        self.start, self.goal = cells

    def validate(self, require_path: bool = True) -> None:
        """Raise MazeError unless start and goal are free cells (and connected)."""
        for name, c in (("start", self.start), ("goal", self.goal)):
            if not 0 <= c < self.width * self.height:
                raise MazeError(f"{name} is not set or off the map")
            if self.walls[c]:
                raise MazeError(f"{name} {self.xy(c)} is on a wall")
        if require_path and not connected(self, self.start, self.goal):
            raise MazeError(f"goal {self.xy(self.goal)} is unreachable from start {self.xy(self.start)}")


def connected(grid: Grid, a: int, b: int) -> bool:
    """Plain flood fill; used for sampling and validation only."""
    if grid.walls[a] or grid.walls[b]:
        return False
    nbrs, walls = grid.neighbours(), grid.walls
    seen = bytearray(len(walls))
    seen[a] = 1
    queue = deque((a,))
    while queue:
        u = queue.popleft()
        if u == b:
            return True
        for v in nbrs[u]:
            if not seen[v] and not walls[v]:
                seen[v] = 1
                queue.append(v)
    return False


def random_maze(size: int, density: float, rng: random.Random, height: int | None = None,
                max_tries: int = 1000) -> Grid:
    """Random maze with exactly round(density * cells) walls and a connected start/goal pair.

    Start and goal are drawn uniformly among distinct free cells and redrawn until connected,
    i.e. uniform over connected pairs (the paper does not say how it samples them).
    """
    height = size if height is None else height
    if size < 2 or height < 1:
        raise MazeError("maze must be at least 2x1 cells")
    if not 0.0 <= density < 1.0:
        raise MazeError(f"density must be in [0, 1), got {density}")
    n = size * height
    n_walls = round(density * n)
    if n - n_walls < 2:
        raise MazeError("density leaves fewer than two free cells")
    for _ in range(max_tries):
        walls = bytearray(n)
        for c in rng.sample(range(n), n_walls):
            walls[c] = WALL
        free = [c for c in range(n) if not walls[c]]
        grid = Grid(size, height, walls)
        for _ in range(20):
            grid.start, grid.goal = rng.sample(free, 2)
            if connected(grid, grid.start, grid.goal):
                return grid
    raise MazeError(f"could not sample a connected start/goal pair at density {density}")
