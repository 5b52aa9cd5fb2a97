"""Moving AI benchmark I/O: ``.map`` grids and ``.scen`` scenario lists (movingai.com format)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .grid import Grid, MazeFileError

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
            raise MazeFileError(f"{name}: malformed header line {i + 1}: {lines[i]!r}")
        header[parts[0]] = parts[1]
        i += 1
    try:
        height, width = _integer(header["height"]), _integer(header["width"])
    except (KeyError, ValueError):
        raise MazeFileError(f"{name}: header needs integer 'height' and 'width' before 'map'") from None
    if i == len(lines) or height < 1 or width < 1:
        raise MazeFileError(f"{name}: missing 'map' line or empty map")
    rows = lines[i + 1:i + 1 + height]
    if len(rows) != height:
        raise MazeFileError(f"{name}: expected {height} map rows, found {len(rows)}")
    if any(line.strip() for line in lines[i + 1 + height:]):
        raise MazeFileError(f"{name}: more than the {height} map rows its header announces")
    for y, row in enumerate(rows):  # before allocating: the header's width may be absurd
        if len(row) != width:
            raise MazeFileError(f"{name}: row {y} has {len(row)} cells, expected {width}")
    walls = bytearray(width * height)
    for y, row in enumerate(rows):
        for x, ch in enumerate(row):
            if ch in BLOCKED:
                walls[y * width + x] = 1
            elif ch not in PASSABLE:
                raise MazeFileError(f"{name}: unknown terrain {ch!r} at ({x},{y})")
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
            raise MazeFileError(f"{path}:{n}: expected 9 fields, found {len(parts)}")
        try:
            b, w, h, sx, sy, gx, gy = (_integer(parts[j]) for j in (0, 2, 3, 4, 5, 6, 7))
            out.append(Scenario(b, parts[1], w, h, (sx, sy), (gx, gy), _number(parts[8])))
        except ValueError:
            raise MazeFileError(f"{path}:{n}: non-numeric field in {line.strip()!r}") from None
    if not out:
        raise MazeFileError(f"{path}: no scenarios")
    return out


def format_scen(scenarios: list[Scenario]) -> str:
    lines = ["version 1"]
    for s in scenarios:
        lines.append("\t".join(map(str, (s.bucket, s.map_name, s.width, s.height, *s.start, *s.goal,
                                           f"{s.optimal:g}"))))
    return "\n".join(lines) + "\n"


def _integer(text: str) -> int:
    """A decimal integer as Moving AI files write them: ASCII digits only (no `2_0`, no other scripts)."""
    digits = text[1:] if text[:1] in "+-" else text
    if not (digits.isascii() and digits.isdigit()):
        raise ValueError(f"not an integer: {text!r}")
    return int(text)


def _number(text: str) -> float:
    """A decimal number in ASCII (the optimal length); float() alone would take `1_0` and other scripts."""
    if not text.isascii() or "_" in text:
        raise ValueError(f"not a number: {text!r}")
    return float(text)


def _read(path: str | Path) -> str:
    """The text of an input file; an unreadable or binary file is an input error."""
    try:
        return Path(path).read_text()
    except OSError as exc:
        raise MazeFileError(f"cannot read {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise MazeFileError(f"{path}: not a text file") from None
