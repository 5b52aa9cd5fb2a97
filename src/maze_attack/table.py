"""The table of advantageous windows: counts per canonical window, saved as versioned JSON."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from adversarial_translate.files import write_atomically

from .grid import MazeError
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
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise MazeError(f"not a {FORMAT} file")
        if data.get("version") != VERSION:
            raise MazeError(f"unsupported table version {data.get('version')!r} (expected {VERSION})")
        try:
            counts = {str(w["window"]): int(w["count"]) for w in data["windows"]}
            stats = {str(w["window"]): {k: v for k, v in w.items() if k not in ("window", "count")}
                     for w in data["windows"]}
            return cls(counts, bool(data.get("reflect", False)), dict(data.get("params", {})),
                       bool(data.get("anchored", False)), {k: v for k, v in stats.items() if v})
        except (KeyError, TypeError, ValueError) as exc:
            raise MazeError(f"malformed window table: {exc}") from None


def save_table(table: WindowTable, path: str | Path) -> None:
    """Atomic write: a half-written table is never visible under ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, json.dumps(table.to_json(), indent=1) + "\n")


def load_table(path: str | Path) -> WindowTable:
    try:
        with open(path) as fh:
            data = json.load(fh)
    except OSError as exc:
        raise MazeError(f"cannot read table {path}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise MazeError(f"table {path} is not valid JSON: {exc}") from None
    return WindowTable.from_json(data)


def shipped_table(name: str) -> WindowTable:
    """One of the default tables shipped in ``maze_attack/tables`` (e.g. ``"informed"``)."""
    path = TABLE_DIR / f"{name}.json"  # beside the module, so editable and wheel installs agree
    if not path.is_file():
        raise MazeError(f"no shipped table named {name!r}")
    return load_table(path)
