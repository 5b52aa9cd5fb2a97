"""Plain ASCII mazes: ``#`` wall, ``.`` free, ``S`` start, ``G`` goal; one row per line.

Also the loader that picks this format or Moving AI ``.map`` by looking at the file.
"""
from __future__ import annotations

from pathlib import Path

from .grid import Grid, MazeFileError
from .movingai import _read, parse_map


def parse_ascii(text: str, name: str = "maze") -> Grid:
    rows = [r.rstrip("\n") for r in text.splitlines() if r.strip()]
    if not rows:
        raise MazeFileError(f"{name}: empty maze")
    width = len(rows[0])
    walls = bytearray(width * len(rows))
    start = goal = -1
    for y, row in enumerate(rows):
        if len(row) != width:
            raise MazeFileError(f"{name}: row {y} has {len(row)} cells, expected {width}")
        for x, ch in enumerate(row):
            c = y * width + x
            if ch == "#":
                walls[c] = 1
            elif ch in "SG":
                if (start if ch == "S" else goal) >= 0:
                    raise MazeFileError(f"{name}: more than one {ch}")
                start, goal = (c, goal) if ch == "S" else (start, c)
            elif ch != ".":
                raise MazeFileError(f"{name}: unknown character {ch!r} at ({x},{y})")
    return Grid(width, len(rows), walls, start, goal)


def format_ascii(grid: Grid, marks: dict[int, str] | None = None) -> str:
    marks = dict(marks or {})
    marks.setdefault(grid.start, "S")
    marks.setdefault(grid.goal, "G")
    return "\n".join("".join(marks.get(c, "#" if grid.walls[c] else ".")
                             for c in range(y * grid.width, (y + 1) * grid.width))
                     for y in range(grid.height)) + "\n"


def load_maze(path: str | Path) -> Grid:
    """Read a Moving AI ``.map`` (starts with a ``type`` line) or an ASCII maze."""
    text = _read(path)
    if text.lstrip().startswith(("type", "height", "width")):
        return parse_map(text, str(path))
    return parse_ascii(text, str(path))
