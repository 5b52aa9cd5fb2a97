"""Online window tables: windows of an executing agent's last steps that end in the operator whose
removal, right then, hurt it most often. Algorithm 1 replayed online.

For each training task the agent model plans; then at every step t of its plan the model re-plans
from the state it stands in without the operator it is about to apply. When that raises the cost
still to go (or leaves no plan), the window of the last steps ending in that operator is counted.
A blackbox adversary (strategy=table) then needs no search at all to decide: it matches the
window of what it saw the agent do plus its guess of the next operator.

Tables are JSON window tables (windows/table.py) with `parameters.kind = "online"`, shipped under
tables/online/, else cached like the offline ones, else built from tasks derived from the target.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Iterable

from fast_downward.translate.sas_tasks import SASTask

from ...errors import TableError
from ..core.budget import Budget
from ..core.domain import DomainInfo
from ..core.progress_log import ProgressLog
from ..oracle.fd_search import Oracle
from ..oracle.planner_config import from_text
from ..windows.canonical import canonical_key, canonical_text
from ..windows.table_builder import extract_window
from ..windows.table import TableEntry, WindowTable, load
from ..windows.table_lookup import SHIPPED, cache_dir, cached_or_built
from ..windows.task_search import trace
from ..windows.task_view import TaskView
from ..windows.training import TrainingTask, derived_tasks
from ..windows.estimate import RelaxedEstimate

KIND = "online"
SHIPPED_ONLINE = SHIPPED / "online"


@dataclass
class OnlineBuildParameters:
    kind: str = KIND
    tasks: int = 30
    window: int = 3
    keep: int = 200
    seed: int = 0
    planner: str = "lama-first"
    call_time: float = 2.0
    jobs: int = 2


def damaging_steps(item: TrainingTask, params: OnlineBuildParameters, budget: Budget) -> list[tuple[object, float]]:
    """(window, damage) for each step of the model's plan where removing the next operator hurts."""
    oracle = Oracle(item.task, from_text(params.planner, check=False), budget, jobs=params.jobs,
                    call_time_cap=params.call_time)
    try:
        base = oracle.solve()
        if not base.solved or not base.plan:
            return []
        view = TaskView(item.task)
        states = trace(view, base.plan)
        estimate = RelaxedEstimate(view)
        steps = range(len(base.plan))
        rest = [sum(view.cost(op) for op in base.plan[t:]) for t in steps]
        asks = [t for t in steps if estimate.h_ff(states[t], {base.plan[t]}) < math.inf]  # others: dead ends
        answers = dict(zip(asks, oracle.solve_many([frozenset({base.plan[t]}) for t in asks],
                                                   initials=[states[t] for t in asks])))
        found = []
        for t in steps:
            answer = answers.get(t)
            if answer is None or answer.unsolvable:
                damage = math.inf
            elif answer.solved:
                damage = answer.cost - rest[t]
            else:
                continue
            if damage > 0:
                found.append((extract_window(view, base.plan, t, params.window, states), damage))
        return found
    finally:
        oracle.close()


def build_online_table(tasks: Iterable[TrainingTask], total: int, domain: DomainInfo,
                       params: OnlineBuildParameters, budget: Budget,
                       log: Callable[[str], None] | None = None) -> WindowTable:
    start = time.monotonic()
    found: dict[str, TableEntry] = {}
    done = damaging = 0
    progress = ProgressLog(log)
    for item in tasks:
        if budget.expired():
            break
        for window, _ in damaging_steps(item, params, budget):
            damaging += 1
            key = canonical_key(window, domain.constants)
            if key in found:
                found[key].count += 1
            else:
                found[key] = TableEntry(key, 1, item.name, canonical_text(window, domain.constants), window.as_json())
        done += 1
        progress.maybe(lambda: f"online window table: {done}/{total} tasks, {len(found)} windows")
    kept = sorted(found.values(), key=lambda entry: -entry.count)[: params.keep]
    stats = {"tasks_used": done, "damaging_steps": damaging, "windows_found": len(found),
             "windows_kept": len(kept), "build_seconds": round(time.monotonic() - start, 2)}
    return WindowTable(domain.as_json(), asdict(params), kept, stats=stats)


def shipped_online_table(domain: DomainInfo) -> WindowTable | None:
    for path in sorted(SHIPPED_ONLINE.glob("*.json")):
        try:
            table = load(path)
        except TableError:
            continue
        if domain.schema_hash in {table.domain.get("schema_hash"), *table.domain.get("schema_hashes", [])}:
            table.source = f"shipped:online/{path.name}"
            return table
    return None


def _cache_path(domain: DomainInfo, params: OnlineBuildParameters) -> Path:
    settings = {k: v for k, v in asdict(params).items() if k != "jobs"}
    digest = hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()[:12]
    return cache_dir() / f"online-{domain.name}-{domain.schema_hash}-{digest}.json"


def online_table(task: SASTask, domain: DomainInfo | None, params: OnlineBuildParameters, budget: Budget,
                 log: Callable[[str], None], given: str | None = None) -> tuple[WindowTable, list[str]]:
    """`table=PATH`, the shipped table, the cached one, or one built now from derived tasks (and cached)."""
    notes: list[str] = []
    if given:
        table = load(given)
        table.source = given
        if domain is not None:
            note = table.compatibility(domain)
            notes += [note] if note else []
        return table, notes
    shipped = shipped_online_table(domain) if domain is not None else None
    if shipped is not None:
        return shipped, notes

    def build() -> WindowTable:
        log(f"Adversary online: no online window table for this domain; building one from {params.tasks} "
            "derived tasks")
        info = domain or DomainInfo("unknown", frozenset(), "unknown", "unknown")
        return build_online_table(derived_tasks(task, params.tasks, 3, params.seed, "target"), params.tasks, info,
                                  params, budget, log)
    path = _cache_path(domain, params) if domain is not None else None
    table, built_notes = cached_or_built(path, build, budget, "online window table")
    return table, notes + built_notes
