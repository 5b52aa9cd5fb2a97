"""Moving AI benchmark I/O: ``.map`` grids and ``.scen`` scenario lists (movingai.com format)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .grid import Grid, MazeError

PASSABLE, BLOCKED = set(".GS"), set("@OTW")


@dataclass(frozen=True)
class Scenario:
    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float


def parse_map(text: str, name: str = "map") -> Grid:
    lines = text.splitlines()
    header: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].strip() != "map":
        parts = lines[i].split()
        if len(parts) != 2:
            raise MazeError(f"{name}: malformed header line {i + 1}: {lines[i]!r}")
        header[parts[0]] = parts[1]
        i += 1
    try:
        height, width = int(header["height"]), int(header["width"])
    except (KeyError, ValueError):
        raise MazeError(f"{name}: header needs integer 'height' and 'width' before 'map'") from None
    if i == len(lines) or height < 1 or width < 1:
        raise MazeError(f"{name}: missing 'map' line or empty map")
    rows = lines[i + 1:i + 1 + height]
    if len(rows) != height:
        raise MazeError(f"{name}: expected {height} map rows, found {len(rows)}")
    walls = bytearray(width * height)
    for y, row in enumerate(rows):
        if len(row) != width:
            raise MazeError(f"{name}: row {y} has {len(row)} cells, expected {width}")
        for x, ch in enumerate(row):
            if ch in BLOCKED:
                walls[y * width + x] = 1
            elif ch not in PASSABLE:
                raise MazeError(f"{name}: unknown terrain {ch!r} at ({x},{y})")
    return Grid(width, height, walls)


def read_map(path: str | Path) -> Grid:
    return parse_map(_read(path), str(path))


def format_map(grid: Grid) -> str:
    rows = ["".join("@" if grid.walls[y * grid.width + x] else "." for x in range(grid.width))
            for y in range(grid.height)]
    return f"type octile\nheight {grid.height}\nwidth {grid.width}\nmap\n" + "\n".join(rows) + "\n"


def read_scen(path: str | Path) -> list[Scenario]:
    out = []
    for n, line in enumerate(_read(path).splitlines(), 1):
        if not line.strip() or line.startswith("version"):
            continue
        parts = line.split("\t") if "\t" in line else line.split()
        if len(parts) != 9:
            raise MazeError(f"{path}:{n}: expected 9 fields, found {len(parts)}")
        try:
            b, w, h, sx, sy, gx, gy = (int(parts[j]) for j in (0, 2, 3, 4, 5, 6, 7))
            out.append(Scenario(b, parts[1], w, h, (sx, sy), (gx, gy), float(parts[8])))
        except ValueError:
            raise MazeError(f"{path}:{n}: non-numeric field in {line.strip()!r}") from None
    if not out:
        raise MazeError(f"{path}: no scenarios")
    return out


def format_scen(scenarios: list[Scenario]) -> str:
    lines = ["version 1"]
    for s in scenarios:
        lines.append("\t".join(map(str, (s.bucket, s.map_name, s.width, s.height, *s.start, *s.goal,
                                           f"{s.optimal:g}"))))
    return "\n".join(lines) + "\n"


def _read(path: str | Path) -> str:
    try:
        return Path(path).read_text()
    except OSError as exc:
        raise MazeError(f"cannot read {path}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise MazeError(f"{path}: not a text file") from None
