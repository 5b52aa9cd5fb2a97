"""The table of advantageous windows as a JSON file: load with clear errors, save atomically.

Layout (schema_version 1):
  {"format": "adversarial-downward window table", "schema_version": 1,
   "domain": {"name", "schema_hash", "signature_hash", "constants"},
   "parameters": {...how it was built...}, "attack": {"search", "h"} (optional defaults),
   "stats": {...}, "windows": [{"key", "count", "first_task", "canonical", "example"}, ...]}
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...errors import TableError
from ...files import write_atomically
from ..core.domain import DomainInfo
from .canonical import Window, canonical_key, quick_signature
from .search_heuristics import HEURISTICS
from .task_search import ALGORITHMS

FORMAT = "adversarial-downward window table"
SCHEMA_VERSION = 1


@dataclass
class TableEntry:
    key: str
    count: int
    first_task: str
    canonical: dict[str, Any]
    example: dict[str, Any] | None = None

    @property
    def signature(self) -> tuple:
        """quick_signature of the window, recovered from its canonical text."""
        schemas = tuple(op.strip("()").split()[0] for op in self.canonical["ops"])
        states = tuple(tuple(sorted(atom.split("(", 1)[0] for atom in state))
                       for state in self.canonical["states"])
        return schemas, states

    def as_json(self) -> dict[str, Any]:
        data = {"key": self.key, "count": self.count, "first_task": self.first_task,
                "canonical": self.canonical}
        if self.example is not None:
            data["example"] = self.example
        return data


@dataclass
class WindowTable:
    domain: dict[str, Any]
    parameters: dict[str, Any]
    entries: list[TableEntry] = field(default_factory=list)
    attack: dict[str, Any] = field(default_factory=dict)
    stats: dict[str, Any] = field(default_factory=dict)
    source: str = ""  # where it was loaded from, for reports

    def __post_init__(self) -> None:
        self.reindex()

    def reindex(self) -> None:
        self.by_key = {entry.key: entry for entry in self.entries}
        self.signatures = {entry.signature for entry in self.entries}
        self.schema_sequences = {signature[0] for signature in self.signatures}

    @property
    def window_size(self) -> int:
        return int(self.parameters.get("window", 4))

    @property
    def constants(self) -> frozenset[str]:
        return frozenset(self.domain.get("constants", []))

    def match(self, window: Window) -> TableEntry | None:
        """The entry equivalent to `window`, if any (cheap checks first)."""
        if window.schemas not in self.schema_sequences:
            return None
        if quick_signature(window) not in self.signatures:
            return None
        return self.by_key.get(canonical_key(window, self.constants))

    def compatibility(self, domain: DomainInfo) -> str | None:
        """None when the table was built for this domain's schemas; a note when only the
        predicates agree (per-instance compiled IPC domains); raises TableError otherwise."""
        if domain.schema_hash in (self.domain.get("schema_hash"), *self.domain.get("schema_hashes", [])):
            return None
        if self.domain.get("signature_hash") == domain.signature_hash:
            return (f"table built on other action schemas of domain {self.domain.get('name')} "
                    f"(same predicates); windows over operators the target lacks cannot match")
        where = f" {self.source}" if self.source else ""
        raise TableError(f"window table{where} is for domain {self.domain.get('name')!r} "
                         f"(schema hash {self.domain.get('schema_hash')}), not {domain.name!r} "
                         f"(schema hash {domain.schema_hash})")

    def as_json(self) -> dict[str, Any]:
        return {"format": FORMAT, "schema_version": SCHEMA_VERSION, "domain": self.domain,
                "parameters": self.parameters, "attack": self.attack, "stats": self.stats,
                "windows": [entry.as_json() for entry in self.entries]}


def save(table: WindowTable, path: str | Path) -> None:
    write_atomically(Path(path), json.dumps(table.as_json(), indent=1, sort_keys=False) + "\n")


def load(path: str | Path) -> WindowTable:
    path = Path(path)
    if path.is_dir():
        raise TableError(f"cannot read window table {path}: it is a directory")
    try:
        text = path.read_text()
    except OSError as error:
        raise TableError(f"cannot read window table {path}: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise TableError(f"window table {path} is not a text file (not UTF-8 JSON)") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise TableError(f"window table {path} is corrupt (not JSON: {error.msg} at line {error.lineno})") from None
    except RecursionError:
        raise TableError(f"window table {path} is corrupt (nested too deeply)") from None
    return from_json(data, str(path))


def table_file(text: str) -> str:
    """A SPEC `table=` value: a readable, valid window table, checked when the SPEC is read, whether
    or not the attack ends up using it (TableError, an input error, otherwise)."""
    load(text)
    return text


def from_json(data: Any, source: str = "") -> WindowTable:
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise TableError(f"{source} is not a window table (no \"format\": \"{FORMAT}\")")
    version = data.get("schema_version")
    if type(version) is not int or version != SCHEMA_VERSION:
        raise TableError(f"window table {source} has schema version {version!r}, this program reads "
                         f"version {SCHEMA_VERSION} (the integer): rebuild it with build-window-table")
    try:
        domain = dict(data["domain"])
        for name in ("name", "schema_hash", "signature_hash"):
            if not isinstance(domain.get(name), str):
                raise KeyError(f"domain.{name}")
        entries = [TableEntry(str(w["key"]), int(w["count"]), str(w.get("first_task", "")),
                              {"ops": list(w["canonical"]["ops"]),
                               "states": [list(s) for s in w["canonical"]["states"]]},
                              w.get("example"))
                   for w in data["windows"]]
        for entry in entries:
            entry.signature  # validates the canonical text
            if entry.count < 1:
                raise ValueError(f"count {entry.count} of window {entry.key}")
        parameters = dict(data.get("parameters", {}))
        window = parameters.get("window", 4)
        if type(window) is not int or window < 2:  # the smallest window: two states, one operator
            raise ValueError(f"parameters.window = {window!r} (states per window: an integer >= 2)")
        if not isinstance(domain.get("constants", []), list) or not all(
                isinstance(c, str) for c in domain.get("constants", [])):
            raise ValueError("domain.constants")
        attack = data.get("attack") or {}
        if not isinstance(attack, dict) or not all(isinstance(attack.get(key, ""), str) for key in ("search", "h")):
            raise ValueError("attack (the recommended search and h are names)")
        if attack.get("search") not in (None, *ALGORITHMS) or attack.get("h") not in (None, *HEURISTICS):
            raise ValueError(f"attack = {attack!r} (unknown search or heuristic)")
        table = WindowTable(domain, parameters, entries,
                            dict(data.get("attack") or {}), dict(data.get("stats") or {}), source)
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as error:
        raise TableError(f"window table {source} is corrupt (bad or missing field {error})") from None
    return table
