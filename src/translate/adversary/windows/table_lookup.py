"""Which window table an attack uses: the one given, a shipped default, or a cached derived one.

Order: `table=PATH` (must fit the domain, else an input error); a table shipped in
adversarial_translate/tables/ whose schema hash is the domain's; a table in the user cache
(XDG_CACHE_HOME or ~/.cache, under adversarial-downward/) keyed by domain hash and build
parameters; failing all, one built now from tasks derived from the target problem and cached,
so a second run reuses it. A build may be given a time (the window method's build-time=): one cut
short is cached with the tasks it finished, and the next build goes on from there.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from dataclasses import asdict
from pathlib import Path
from typing import Callable

from fast_downward.translate.sas_tasks import SASTask

from ...errors import TableError
from ..core.budget import MIN_CALL_S, Budget
from ..core.domain import DomainInfo
from ..oracle.planner_config import PlannerConfig
from .table_builder import BuildParameters, build_table
from .training import derived_tasks
from .table import WindowTable, load, save

# when a table must be built: (the seconds it may take, None: no limit; a note saying why)
BuildTime = Callable[[], "tuple[float | None, str | None]"]

SHIPPED = Path(__file__).resolve().parents[2] / "tables"


def cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "adversarial-downward"


@functools.lru_cache(maxsize=1)
def _shipped_index() -> tuple[tuple[Path, frozenset[str], int], ...]:
    """(path, schema hashes, window size) of each usable shipped table, read once per process: an
    attack looks tables up more than once, and a first attack on a new domain reads all of them."""
    index = []
    for path in sorted(SHIPPED.glob("*.json")):
        try:
            table = load(path)
        except TableError:
            continue
        hashes = frozenset({table.domain.get("schema_hash"), *table.domain.get("schema_hashes", [])})
        index.append((path, hashes, table.window_size))
    return tuple(index)


def shipped_table(domain: DomainInfo, window: int | None) -> WindowTable | None:
    """The shipped default table for exactly this domain's schemas, if any."""
    for path, hashes, size in _shipped_index():
        if domain.schema_hash in hashes and (window is None or size == window):
            table = load(path)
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


def cached_table(path: Path | None, notes: list[str], what: str = "table") -> WindowTable | None:
    """The table cached at `path`, if there is a usable one (an unusable one is noted and ignored)."""
    if path is None or not path.is_file():
        return None
    try:
        table = load(path)
    except TableError as error:
        notes.append(f"ignored unusable cached {what} ({error}); rebuilding")
        return None
    table.source = f"cache:{path}"
    return table


def _cache(table: WindowTable, path: Path | None, what: str, notes: list[str]) -> None:
    if path is None:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        save(table, path)
        table.source = f"cache:{path}"
    except OSError as error:
        notes.append(f"could not cache the {what} in {path.parent}: {error.strerror or error}")


def cached_or_built(path: Path | None, build: Callable[[], WindowTable], budget: Budget,
                    what: str = "table") -> tuple[WindowTable, list[str]]:
    """The table cached at `path`, or `build()` now, then cached there (not when the time budget ran
    out while building: a table built in a hurry is used once, not kept)."""
    notes: list[str] = []
    table = cached_table(path, notes, what)
    if table is not None:
        return table, notes
    table = build()
    table.source = "built (not cached)"
    if budget.exhausted:
        notes.append(f"the time budget ran out while building the {what}; it was used but not cached")
    else:
        _cache(table, path, what, notes)
    return table, notes


def is_complete(table: WindowTable) -> bool:
    """Whether a build went through all its tasks (tables from before partial builds always did)."""
    return table.stats.get("tasks_used", 0) >= table.stats.get("tasks_total", 0)


def derived_table(task: SASTask, domain: DomainInfo | None, params: BuildParameters, goal_size: int,
                  primary: PlannerConfig, fallback: PlannerConfig | None, budget: Budget,
                  log, build_time: BuildTime | None = None) -> tuple[WindowTable, list[str]]:
    """The cached table for this domain and parameters, built on from tasks derived from `task` for
    at most the seconds `build_time()` gives, when a build is needed (None: until done or out of
    budget; it also gives a note). A build cut short is cached as it is, its `tasks_used` tasks done,
    and the next attack on the domain goes on from there."""
    path = cache_path(domain, params, goal_size) if domain is not None else None
    notes: list[str] = []
    prior = cached_table(path, notes)
    if prior is not None and is_complete(prior):
        return prior, notes
    seconds, note = build_time() if build_time is not None else (None, None)
    notes += [note] if note else []
    done = int(prior.stats.get("tasks_used", 0)) if prior is not None else 0
    remaining = budget.remaining()
    limit = seconds if remaining is None else remaining if seconds is None else min(seconds, remaining)
    if limit is not None and limit <= MIN_CALL_S:
        table = prior or WindowTable({}, asdict(params), stats={"tasks_used": 0, "tasks_total": params.tasks},
                                     source="none")
    else:
        tasks = derived_tasks(task, params.tasks, goal_size, params.seed, "target")[done:]
        log(f"Adversary window: {'building on the partial' if prior else 'no'} table for this domain; "
            f"building {'it' if prior else 'one'} from {len(tasks)} derived tasks"
            + (f" for at most {limit:.2f} s" if limit is not None else ""))
        info = domain or DomainInfo("unknown", frozenset(), "unknown", "unknown")
        table = build_table(tasks, len(tasks), info, params, primary, fallback, Budget(limit),
                            log=log, prior=prior)
        if table.stats["tasks_used"] > done:
            _cache(table, path, "table", notes)
        else:
            table.source = prior.source if prior else "none"
    if not is_complete(table):
        used, total = table.stats.get("tasks_used", 0), table.stats.get("tasks_total", params.tasks)
        notes.append(f"window table: {used} of {total} derived tasks done within the build time "
                     f"({limit or 0:.2f} s); later attacks on this domain build on it")
    return table, notes
