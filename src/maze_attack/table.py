"""The table of advantageous windows: counts per canonical window, saved as versioned JSON."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from adversarial_translate.files import write_atomically

from .grid import MazeError, MazeFileError
from .windows import Ring, anchored_ring_at, ring_at, ring_code, rotations, rows_to_ring

FORMAT = "maze-attack-window-table"
VERSION = 1
TABLE_DIR = Path(__file__).resolve().parent / "tables"


@dataclass
class WindowTable:
    """Windows (canonical row strings) with how often each was the most adversarial one."""

    counts: dict[str, int]
    reflect: bool = False
    params: dict = field(default_factory=dict)
    anchored: bool = False  # windows mark the agent's cell (see windows.anchored_ring_at)
    stats: dict[str, dict] = field(default_factory=dict)  # optional per-window trial statistics

    def __post_init__(self) -> None:
        # Expand each class into all its rotated rings once, so a lookup is one set test.
        codes = set()
        for rows in self.counts:
            for image in rotations(rows_to_ring(rows), self.reflect):
                codes.add(ring_code(image))
        self._codes = frozenset(codes)

    def __len__(self) -> int:
        return len(self.counts)

    def matches(self, ring: Ring) -> bool:
        return ring_code(ring) in self._codes

    def window_at(self, walls: bytearray, width: int, height: int, cell: int, agent: int) -> Ring:
        """The window this table is keyed on, taken around ``cell`` with the agent at ``agent``."""
        if self.anchored:
            return anchored_ring_at(walls, width, height, cell, agent)
        return ring_at(walls, width, height, cell)

    def to_json(self) -> dict:
        windows = [{"window": w, "count": c, **self.stats.get(w, {})} for w, c in
                   sorted(self.counts.items(), key=lambda kv: (-kv[1], kv[0]))]
        return {"format": FORMAT, "version": VERSION, "reflect": self.reflect, "anchored": self.anchored,
                "params": self.params, "windows": windows}

    @classmethod
    def from_json(cls, data: object) -> "WindowTable":
        """A table from parsed JSON; MazeError names the first field that is not as saved."""
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise MazeError(f"not a {FORMAT} file")
        version = data.get("version")
        if type(version) is not int or version != VERSION:
            raise MazeError(f"unsupported table version {version!r} (expected {VERSION})")
        windows, params = data.get("windows"), data.get("params", {})
        if not isinstance(windows, list) or not all(isinstance(w, dict) for w in windows):
            raise MazeError("malformed window table: 'windows' is not a list of objects")
        if not isinstance(params, dict):
            raise MazeError("malformed window table: 'params' is not an object")
        flags = {name: data.get(name, False) for name in ("reflect", "anchored")}
        for name, value in flags.items():
            if not isinstance(value, bool):
                raise MazeError(f"malformed window table: {name!r} is {value!r}, not true or false")
        counts, stats = {}, {}
        for w in windows:
            window, count = w.get("window"), w.get("count")
            if not isinstance(window, str) or type(count) is not int or count < 0:
                raise MazeError(f"malformed window table: entry {w!r:.80} needs a window string and a count >= 0")
            counts[window] = count
            extra = {k: v for k, v in w.items() if k not in ("window", "count")}
            if extra:
                stats[window] = extra
        try:
            return cls(counts, flags["reflect"], dict(params), flags["anchored"], stats)
        except ValueError as exc:  # a window that is not 3x3 rows
            raise MazeError(f"malformed window table: {exc}") from None


def save_table(table: WindowTable, path: str | Path) -> None:
    """Atomic write: a half-written table is never visible under ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, json.dumps(table.to_json(), indent=1) + "\n")


def load_table(path: str | Path) -> WindowTable:
    """A table file: one that cannot be read is an input error (MazeFileError), one that reads but
    is not a table a bad value (MazeError), like the planner's window tables."""
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise MazeFileError(f"cannot read table {path}: {exc.strerror or exc}") from None
    try:
        data = json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise MazeError(f"table {path} is not a text file") from None
    except json.JSONDecodeError as exc:
        raise MazeError(f"table {path} is not valid JSON: {exc}") from None
    except RecursionError:
        raise MazeError(f"table {path} is nested too deeply to be a window table") from None
    return WindowTable.from_json(data)


def shipped_table(name: str) -> WindowTable:
    """One of the default tables shipped in ``maze_attack/tables`` (e.g. ``"informed"``)."""
    path = TABLE_DIR / f"{name}.json"  # beside the module, so editable and wheel installs agree
    if not path.is_file():
        raise MazeError(f"no shipped table named {name!r}")
    return load_table(path)
