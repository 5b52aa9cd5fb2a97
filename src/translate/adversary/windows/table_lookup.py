"""Which window table an attack uses: the one given, a shipped default, or a cached derived one.

Order: `table=PATH` (must fit the domain, else an input error); a table shipped in
adversarial_translate/tables/ whose schema hash is the domain's; a table in the user cache
(XDG_CACHE_HOME or ~/.cache, under adversarial-downward/) keyed by domain hash and build
parameters; failing all, one built now from tasks derived from the target problem and cached,
so a second run reuses it.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict
from pathlib import Path
from typing import Callable

from fast_downward.translate.sas_tasks import SASTask

from ...errors import TableError
from ..core.budget import Budget
from ..core.domain import DomainInfo
from ..oracle.planner_config import PlannerConfig
from .table_builder import BuildParameters, build_table
from .training import derived_tasks
from .table import WindowTable, load, save

SHIPPED = Path(__file__).resolve().parents[2] / "tables"


def cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "adversarial-downward"


def shipped_table(domain: DomainInfo, window: int | None) -> WindowTable | None:
    """The shipped default table for exactly this domain's schemas, if any."""
    for path in sorted(SHIPPED.glob("*.json")):
        try:
            table = load(path)
        except TableError:
            continue
        hashes = {table.domain.get("schema_hash"), *table.domain.get("schema_hashes", [])}
        if domain.schema_hash in hashes and (window is None or table.window_size == window):
            table.source = f"shipped:{path.name}"
            return table
    return None


def cache_path(domain: DomainInfo, params: BuildParameters, goal_size: int) -> Path:
    settings = {k: v for k, v in asdict(params).items() if k not in ("jobs", "source")}
    settings["goal_size"] = goal_size
    digest = hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:12]
    return cache_dir() / f"{domain.name}-{domain.schema_hash}-{digest}.json"


def given_table(path: str, domain: DomainInfo | None) -> tuple[WindowTable, str | None]:
    """Load `table=PATH`; raises TableError when it is unusable or for another domain."""
    table = load(path)
    table.source = str(path)
    note = table.compatibility(domain) if domain is not None else None
    return table, note


def cached_or_built(path: Path | None, build: Callable[[], WindowTable], budget: Budget,
                    what: str = "table") -> tuple[WindowTable, list[str]]:
    """The table cached at `path`, or `build()` now, then cached there (not when the time budget ran
    out while building: a table built in a hurry is used once, not kept)."""
    notes: list[str] = []
    if path is not None and path.is_file():
        try:
            table = load(path)
            table.source = f"cache:{path}"
            return table, notes
        except TableError as error:
            notes.append(f"ignored unusable cached {what} ({error}); rebuilding")
    table = build()
    table.source = "built (not cached)"
    if budget.exhausted:
        notes.append(f"the time budget ran out while building the {what}; it was used but not cached")
    elif path is not None:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            save(table, path)
            table.source = f"cache:{path}"
        except OSError as error:
            notes.append(f"could not cache the {what} in {path.parent}: {error.strerror or error}")
    return table, notes


def derived_table(task: SASTask, domain: DomainInfo | None, params: BuildParameters, goal_size: int,
                  primary: PlannerConfig, fallback: PlannerConfig | None, budget: Budget,
                  log) -> tuple[WindowTable, list[str]]:
    """A cached table for this domain and parameters, or one built from derived tasks now."""
    def build() -> WindowTable:
        log(f"Adversary window: no table for this domain; building one from {params.tasks} derived tasks")
        tasks = derived_tasks(task, params.tasks, goal_size, params.seed, "target")
        info = domain or DomainInfo("unknown", frozenset(), "unknown", "unknown")
        return build_table(tasks, len(tasks), info, params, primary, fallback, budget, log=log)
    path = cache_path(domain, params, goal_size) if domain is not None else None
    return cached_or_built(path, build, budget)
