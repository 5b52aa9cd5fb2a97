"""Algorithm 1: build a table of advantageous windows from simple training tasks.

For each task: plan with the adversary's planner (FD's search binary through the oracle),
re-plan without each plan operator, take the window that ends in the most damaging operator
(the n-1 plan steps ending with it, states from the plan trace; shorter when it comes early,
then starting at the initial state), normalize it and count it under its canonical form.
Finally keep the windows seen at least `threshold` times, at most `keep` of them. A build can go on
from a `prior` partial table (one an attack stopped at its build time): its counts are added to.
With a log, a long build reports tasks done and windows found every few seconds
(core/progress_log.py): for logs and for attacks that build a table on the fly.
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import asdict, dataclass
from typing import Callable, Iterable, Sequence

from ..core.budget import Budget
from ..core.domain import DomainInfo
from ..core.progress_log import ProgressLog
from ..relaxed.most_damaging import Scan, most_damaging
from ..oracle.session import PlanningSession
from ..oracle.planner_config import PlannerConfig
from ..relaxed.reachability import RelaxedTask, unsupported_features
from .task_search import trace
from .task_view import State, TaskView
from .training import TrainingTask
from .table import TableEntry, WindowTable
from .canonical import canonical_key, canonical_text, window_from_trace

Progress = Callable[[int, int, str], None]


@dataclass
class BuildParameters:
    tasks: int = 40
    window: int = 4
    threshold: int = 1
    keep: int = 50
    seed: int = 0
    planner: str = "astar(lmcut())"
    fallback: str = "lama-first"
    call_time: float = 2.0
    jobs: int = 2
    source: str = ""


@dataclass
class TaskOutcome:
    status: str  # "window", "no-damage", "unsolved", "trivial", "budget"
    window: object = None
    damage: float | None = None


def extract_window(view: TaskView, plan: tuple[int, ...], position: int, size: int,
                   states: Sequence[State] | None = None):
    """The window of `size` states ending just after plan step `position` (`states`: the plan's
    trace, when the caller has it)."""
    states = states if states is not None else trace(view, plan[: position + 1])
    first = max(0, position - (size - 2))
    return window_from_trace(view, states[first: position + 2], plan[first: position + 1])


def most_damaging_window(item: TrainingTask, primary: PlannerConfig, fallback: PlannerConfig | None,
                         params: BuildParameters, budget: Budget,
                         on_batch: Callable[[Scan], None] | None = None) -> TaskOutcome:
    """Brute force one training task and return its most adversarial window."""
    session = PlanningSession(item.task, primary, fallback, budget, jobs=params.jobs,
                              call_time_cap=params.call_time)
    try:
        base = session.plan()
        if budget.expired():
            return TaskOutcome("budget")
        if not base.solved:
            return TaskOutcome("unsolved")
        if not base.plan:
            return TaskOutcome("trivial")
        # Scanned from the end of the plan, so ties go to the latest step: its window is a
        # full one, not one cut short by the initial state.
        latest_first = list(reversed(list(dict.fromkeys(base.plan))))
        relaxed = None if unsupported_features(item.task) else RelaxedTask(item.task)
        scan = most_damaging(latest_first, frozenset(), base, session.plan_many, session.oracle.jobs,
                             relaxed=relaxed, optimal=session.oracle.planner.optimal, on_batch=on_batch)
        if scan.best is None:
            return TaskOutcome("budget" if budget.expired() else "unsolved")
        best_damage = math.inf if scan.result.unsolvable else scan.result.cost - base.cost
        position = base.plan.index(scan.best)
        if best_damage <= 0:
            return TaskOutcome("no-damage", damage=best_damage)
        view = TaskView(item.task)
        return TaskOutcome("window", extract_window(view, base.plan, position, params.window),
                           best_damage)
    finally:
        session.close()


def build_table(tasks: Iterable[TrainingTask], total: int, domain: DomainInfo, params: BuildParameters,
                primary: PlannerConfig, fallback: PlannerConfig | None, budget: Budget,
                progress: Progress | None = None, extra_schema_hashes: Iterable[str] = (),
                log: Callable[[str], None] | None = None, prior: WindowTable | None = None) -> WindowTable:
    """Algorithm 1 over `tasks` (an iterable of `total` tasks); see the module docstring.

    `progress` is called after each task (a progress bar); `log` gets the throttled progress lines.
    A task the budget cuts short is not counted: the table's `tasks_used` are exactly the tasks done,
    so a build from `prior` (whose `tasks_used` tasks are done) is the same as one build of them all."""
    start = time.monotonic()
    found: dict[str, TableEntry] = {entry.key: copy.copy(entry) for entry in (prior.entries if prior else [])}
    outcomes: dict[str, int] = dict(prior.stats.get("outcomes", {})) if prior else {}
    hashes = {domain.schema_hash, *extra_schema_hashes, *(prior.domain.get("schema_hashes", []) if prior else [])}
    before = int(prior.stats.get("tasks_used", 0)) if prior else 0
    done = 0
    progress_log = ProgressLog(log)

    def status() -> str:
        return f"window table: {before + done}/{before + total} tasks, {len(found)} windows"

    def scanning(scan: Scan) -> None:  # inside one task: its brute-force scan so far
        progress_log.maybe(lambda: f"{status()}, task {done + 1}: "
                                   f"{scan.scanned}/{scan.candidates} plan operators scanned")

    for item in tasks:
        if budget.expired():
            break
        if item.domain is not None:
            hashes.add(item.domain.schema_hash)
        outcome = most_damaging_window(item, primary, fallback, params, budget, scanning)
        if outcome.status == "budget":
            break
        outcomes[outcome.status] = outcomes.get(outcome.status, 0) + 1
        if outcome.window is not None:
            key = canonical_key(outcome.window, domain.constants)
            if key in found:
                found[key].count += 1
            else:
                found[key] = TableEntry(key, 1, item.name, canonical_text(outcome.window, domain.constants),
                                        outcome.window.as_json())
        done += 1
        if progress is not None:
            progress(done, total, f"{len(found)} windows")
        progress_log.maybe(status)
    kept = [entry for entry in found.values() if entry.count >= params.threshold]
    kept.sort(key=lambda entry: -entry.count)  # stable: first seen wins ties
    kept = kept[: params.keep]
    domain_json = domain.as_json()
    if len(hashes) > 1:
        domain_json["schema_hashes"] = sorted(hashes)
    seconds = round(time.monotonic() - start + (float(prior.stats.get("build_seconds", 0)) if prior else 0), 2)
    stats = {"tasks_used": before + done, "tasks_total": before + total, "outcomes": outcomes,
             "windows_found": len(found), "windows_kept": len(kept), "build_seconds": seconds}
    return WindowTable(domain_json, asdict(params), kept, stats=stats)
