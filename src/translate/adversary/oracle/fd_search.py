"""The oracle: "what does FD's search do on this task without these operators?"

It streams the modified task from memory to FD's `downward` binary (no re-translation),
runs calls in parallel, and caches definitive answers by removal set.
"""

from __future__ import annotations

import contextlib
import os
import re
import signal
import subprocess
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import AbstractSet, Callable, Iterable, Sequence

from fast_downward.translate.sas_tasks import SASTask

from ... import fd_install
from ...errors import OracleError, code
from ...resources import available_cores
from ..core.budget import MIN_CALL_S, Budget
from .planner_config import PlannerConfig, with_search_option
from .processes import CANCEL_POLL_S, LIVE, BinaryRun, outgrown, stop_all_calls  # noqa: F401 (stop_all_calls: the translator's)
from .render import SASText
from .symbolic_servers import SymbolicServers

SOLVED, UNSOLVABLE, BOUND, GAVE_UP, TIMEOUT, MEMORY, UNSUPPORTED, SKIPPED, ERROR = (
    "solved", "unsolvable", "no-plan-within-bound", "gave-up", "timeout", "out-of-memory",
    "unsupported", "skipped", "error")
STATUSES = (SOLVED, UNSOLVABLE, BOUND, GAVE_UP, TIMEOUT, MEMORY, UNSUPPORTED, SKIPPED, ERROR)
DEFINITIVE = (SOLVED, UNSOLVABLE, BOUND)
MAX_ARGUMENT_CHARS = 100_000  # a longer removal set goes to the symbolic search in a file
# CPU seconds past a wall-clock cap at which a call's RLIMIT_CPU ends it: never first for a one-threaded search,
# but an orphan's end when its parent died without ending it (a benchmark script killed by SIGTERM left a
# lama-first witness search with a 60 s cap running for 43 CPU minutes, at 13 GB)
ORPHAN_MARGIN_S = 5.0
# FD's search exit codes (by name in its returncodes module) -> our status
_STATUS_BY_CODE_NAME = {"SUCCESS": SOLVED, "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY": SOLVED,
                        "SEARCH_PLAN_FOUND_AND_OUT_OF_TIME": SOLVED,
                        "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY_AND_TIME": SOLVED, "SEARCH_UNSOLVABLE": UNSOLVABLE, "SEARCH_UNSOLVED_INCOMPLETE": GAVE_UP,
                        "SEARCH_UNSOLVABLE_WITHIN_BOUND": BOUND, "SEARCH_OUT_OF_MEMORY": MEMORY,
                        "SEARCH_OUT_OF_TIME": TIMEOUT, "SEARCH_OUT_OF_MEMORY_AND_TIME": TIMEOUT,
                        "SEARCH_UNSUPPORTED": UNSUPPORTED}


@lru_cache(maxsize=1)
def _status_by_exit_code() -> dict[int, str]:
    return {code(name): status for name, status in _STATUS_BY_CODE_NAME.items()}


@dataclass(frozen=True)
class PlanResult:
    """One planner call: status, plan cost and the plan as operator indices."""

    status: str
    cost: float | None = None
    plan: tuple[int, ...] = ()
    time_s: float = 0.0
    planner: str = ""
    message: str = ""
    lower_bound: float | None = None  # an optimal search that gave up: the last f-layer it reached

    @property
    def solved(self) -> bool:
        return self.status == SOLVED

    @property
    def unsolvable(self) -> bool:
        return self.status == UNSOLVABLE


@dataclass
class OracleStats:
    calls: int = 0
    cache_hits: int = 0
    seconds: float = 0.0
    by_status: dict[str, int] = field(default_factory=dict)


def parse_plan(text: str, index_by_name: dict[str, list[int]],
               removed: AbstractSet[int]) -> tuple[tuple[int, ...], float | None]:
    """Operator indices and cost of a `sas_plan` file's text."""
    plan: list[int] = []
    cost: float | None = None
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("("):
            candidates = [i for i in index_by_name.get(line, []) if i not in removed]
            if not candidates:
                raise OracleError(f"FD's plan uses an unknown or removed operator {line}")
            plan.append(candidates[0])
        elif line.startswith("; cost ="):
            cost = float(line.split("=", 1)[1].split()[0])
    return tuple(plan), cost


class Oracle:
    """Runs FD's search binary on the task minus removal sets; thread-safe, cached."""

    def __init__(self, task: SASTask, planner: PlannerConfig, budget: Budget,
                 jobs: int | None = None, call_time_cap: float | None = None,
                 build: str = "release") -> None:
        self.task = task
        self.planner = planner
        self.budget = budget
        self.jobs = jobs or available_cores()
        self.call_time_cap = call_time_cap
        self.binary = fd_install.search_binary(build)
        self._text: SASText | None = None  # rendered on the first call (a task the relaxation answers needs none)
        self._text_lock = threading.Lock()
        self.index_by_name: dict[str, list[int]] = {}
        for index, op in enumerate(task.operators):
            self.index_by_name.setdefault(op.name, []).append(index)
        self.stats = OracleStats()
        self.portfolio = planner.portfolio  # planner=auto's candidates, for replacing one that fails
        self.failed: set[str] = set()  # candidates that ran out of memory on a question
        # set by planner=auto's race (portfolio.py): what to do when the planner it chose runs out of memory
        self.on_memory: Callable[..., PlanResult] | None = None
        self._cache: dict[tuple, PlanResult] = {}
        self._lock = threading.Lock()
        self._workdir = tempfile.TemporaryDirectory(prefix="adversary-oracle-")
        LIVE.workdirs.add(self._workdir.name)
        self._servers: SymbolicServers | None = None  # the symbolic search's, once it is asked

    @property
    def text(self) -> SASText:
        """The task's FD input text, rendered once (0.24 s for 18518 operators on Stackelberg nomystery prob22)."""
        with self._text_lock:  # not self._lock, which a caller may hold (_symbolic_servers)
            if self._text is None:
                self._text = SASText(self.task)
            return self._text

    def close(self) -> None:
        if self._servers is not None:
            self._servers.close()
        self._workdir.cleanup()
        LIVE.workdirs.discard(self._workdir.name)

    def switch_planner(self, planner: PlannerConfig) -> None:
        self.planner = planner

    def mark_failed(self, planner: PlannerConfig) -> tuple[list[PlannerConfig], bool]:
        """`planner` ran out of memory: the portfolio's candidates that have not, and whether another
        question has replaced it as the oracle's planner meanwhile."""
        with self._lock:
            self.failed.add(planner.name)
            return self.other_candidates(planner), self.planner is not planner

    def other_candidates(self, planner: PlannerConfig) -> list[PlannerConfig]:
        """The portfolio's candidates besides `planner` that have not run out of memory."""
        return [c for c in self.portfolio if c.name != planner.name and c.name not in self.failed]

    def solve(self, removed: AbstractSet[int] = frozenset(), bound: float | None = None,
              time_limit: float | None = None, planner: PlannerConfig | None = None,
              cancel: threading.Event | None = None, initial: Sequence[int] | None = None,
              cpu_limit: float | None = None) -> PlanResult:
        """FD's answer on the task without `removed`; `bound` is FD's exclusive cost bound. `planner`
        overrides the oracle's own for this call; setting `cancel` stops the call (status skipped);
        `initial` (a value per variable) replaces the task's initial state; `cpu_limit` caps the
        call's CPU seconds (`time_limit` is wall-clock)."""
        planner = planner or self.planner
        initial = None if initial is None else tuple(initial)
        key = (frozenset(removed), bound, planner.search_args, initial)
        with self._lock:
            if key in self._cache:
                self.stats.cache_hits += 1
                return self._cache[key]
        limit = self.budget.call_limit(time_limit if time_limit is not None else self.call_time_cap)
        if limit is not None and limit <= MIN_CALL_S:
            self.budget.exhausted = True
            return PlanResult(SKIPPED, planner=planner.name, message="time budget exhausted")
        result = self._run(frozenset(removed), bound, limit, planner, cancel, initial, cpu_limit)
        with self._lock:
            self.stats.calls += 1
            self.stats.seconds += result.time_s
            self.stats.by_status[result.status] = self.stats.by_status.get(result.status, 0) + 1
            if result.status in DEFINITIVE:
                self._cache[key] = result
        if result.status == MEMORY and self.on_memory and planner is self.planner and initial is None and cancel is None:
            return self.on_memory(self, planner, removed, bound, time_limit, cpu_limit, result)
        return result

    def cached(self, removed: AbstractSet[int] = frozenset(),
               initial: Sequence[int] | None = None) -> PlanResult | None:
        """The definitive answer `solve` already has for this question with the oracle's planner, if any."""
        key = (frozenset(removed), None, self.planner.search_args, None if initial is None else tuple(initial))
        with self._lock:
            return self._cache.get(key)

    def solve_many(self, removal_sets: Sequence[AbstractSet[int]], bound: float | None = None,
                   time_limit: float | None = None,
                   initials: Sequence[Sequence[int] | None] | None = None,
                   cpu_limit: float | None = None) -> list[PlanResult]:
        """`solve` for each removal set (from its initial state in `initials`, when given), `jobs`
        calls at a time, results in input order."""
        starts = list(initials) if initials is not None else [None] * len(removal_sets)
        return parallel_map(lambda r, s: self.solve(r, bound, time_limit, initial=s, cpu_limit=cpu_limit),
                            list(zip(removal_sets, starts)), self.jobs)

    def _search_args(self, bound: float | None, planner: PlannerConfig) -> list[str]:
        if bound is None:
            return list(planner.search_args)
        return list(with_search_option(planner.search_args, f"bound={int(bound)}"))

    def run_binary(self, removed: AbstractSet[int], args: Sequence[str], limit: float | None,
                   cancel: threading.Event | None = None, initial: Sequence[int] | None = None,
                   cpu_limit: float | None = None, command: Sequence[str] = ()) -> BinaryRun:
        """FD's search binary (or `command`, a program speaking its protocol) with `args` on the task
        without `removed`: the one place a call starts.

        Setting `cancel` kills the call (a watcher thread looks every CANCEL_POLL_S): communicate()
        must write all of stdin in one call, since a retry after its timeout sends no more input."""
        text = self.text.render(frozenset(removed), initial)
        start = time.monotonic()
        if cpu_limit is None and limit is not None:  # a backstop the search cannot reach within `limit`
            cpu_limit = limit + ORPHAN_MARGIN_S
        process = LIVE.start([*(command or [str(self.binary)]), *args], cpu_limit)
        if process is None:
            return BinaryRun(None, "", "", 0.0, stopped=True)
        finished, over_memory = threading.Event(), threading.Event()
        if cancel is not None:
            def watch() -> None:  # waits on the flag, so a set flag ends the call at once (a race's losers)
                while not finished.is_set():
                    stopped = cancel.wait(CANCEL_POLL_S)
                    if finished.is_set():
                        return
                    if stopped or outgrown(cancel, process.pid):
                        if not cancel.is_set():
                            over_memory.set()
                        with contextlib.suppress(OSError):
                            process.kill()
                        return
            threading.Thread(target=watch, daemon=True).start()
        try:
            stdout, stderr = process.communicate(text, timeout=None if limit is None else limit + 0.5)
        except subprocess.TimeoutExpired:
            process.kill()
            stdout, stderr = process.communicate()  # what it printed before: the f-layers it reached
            return BinaryRun(None, stdout or "", stderr or "", time.monotonic() - start)
        finally:
            finished.set()
            LIVE.finish(process)
        if cancel is not None and cancel.is_set() and process.returncode < 0:
            return BinaryRun(None, "", "", time.monotonic() - start, stopped=True)
        if over_memory.is_set():
            return BinaryRun(code("SEARCH_OUT_OF_MEMORY"), stdout, "outgrew its memory window", time.monotonic() - start)
        return BinaryRun(process.returncode, stdout, stderr, time.monotonic() - start)

    def _symbolic_servers(self, planner: PlannerConfig, layers: str) -> SymbolicServers:
        with self._lock:
            if self._servers is None:
                self._servers = SymbolicServers([*planner.command, "--serve", "--layers", layers], self.text.render())
                self.budget.cpu_sources.append(self._servers.live_cpu)
            return self._servers

    def _run(self, removed: frozenset[int], bound: float | None, limit: float | None,
             planner: PlannerConfig, cancel: threading.Event | None = None,
             initial: tuple[int, ...] | None = None, cpu_limit: float | None = None) -> PlanResult:
        handle, plan_path = tempfile.mkstemp(dir=self._workdir.name, suffix=".plan")
        os.close(handle)
        os.unlink(plan_path)
        args = [*self._search_args(bound, planner), "--internal-plan-file", plan_path]
        layers = str(Path(self._workdir.name) / "symbolic-layers")
        if planner.whole_task and initial is None:  # a server that knows the task answers
            run = self._symbolic_servers(planner, layers).ask(removed, bound, plan_path, limit, cancel, cpu_limit)
        elif planner.whole_task:  # another initial state (the online loop's): a call of its own
            listed = ",".join(map(str, sorted(removed)))
            if len(listed) > MAX_ARGUMENT_CHARS:  # Linux takes at most 128 KiB in one argument
                Path(plan_path + ".removed").write_text(listed)
                listed = "@" + plan_path + ".removed"
            args += ["--removed", listed, "--layers", layers]
            run = self.run_binary(frozenset(), args, limit, cancel, initial, cpu_limit, planner.command)
            Path(plan_path + ".removed").unlink(missing_ok=True)
        else:
            run = self.run_binary(removed, args, limit, cancel, initial, cpu_limit, planner.command)
        exit_code, stdout, stderr, elapsed = run.exit_code, run.stdout, run.stderr, run.seconds
        if run.stopped:
            return PlanResult(SKIPPED, planner=planner.name, message="the call was stopped")
        if exit_code is None:
            return PlanResult(TIMEOUT, time_s=elapsed, planner=planner.name, lower_bound=_bound(planner, stdout))
        status = _status_by_exit_code().get(exit_code, ERROR)
        if exit_code < 0:
            status = TIMEOUT if -exit_code in (signal.SIGKILL, signal.SIGXCPU) else ERROR
        if status in (TIMEOUT, MEMORY):
            return PlanResult(status, time_s=elapsed, planner=planner.name, message=f"exit code {exit_code}",
                              lower_bound=_bound(planner, stdout))
        if status == ERROR:  # never read as "no plan": the attack stops and says why
            tail = (stderr or stdout).strip().splitlines()[-1:]
            raise OracleError(f"FD's search ({planner.name}) failed on a modified task: exit code "
                              f"{exit_code}" + (f": {tail[0]}" if tail else ""))
        if status != SOLVED:
            return PlanResult(status, time_s=elapsed, planner=planner.name, message=f"exit code {exit_code}")
        plan_file = _latest_plan(Path(plan_path))
        plan_text = plan_file.read_text()
        plan_file.unlink()
        plan, cost = parse_plan(plan_text, self.index_by_name, removed)
        return PlanResult(SOLVED, cost=cost, plan=plan, time_s=elapsed, planner=planner.name)


_F_LAYER = re.compile(r"\] f = (\d+(?:\.\d+)?)\b")


def _bound(planner: PlannerConfig, log: str) -> float | None:
    """What a search that gave up proved about the optimum: its last f-layer if it is optimal."""
    return _f_layer(log) if planner.optimal else None


def _f_layer(log: str) -> float | None:
    """The last f-layer FD's A* reported ("f = N, ..." each time it rises): with an admissible
    heuristic, every node A* expands has f <= the optimum, so this is a lower bound on the optimum."""
    layers = _F_LAYER.findall(log)
    return float(layers[-1]) if layers else None


def parallel_map(call, arguments: Sequence[tuple], jobs: int) -> list:
    """`call(*a)` for each argument tuple, `jobs` at a time in threads (planner calls wait on FD's
    processes), results in input order."""
    if jobs <= 1 or len(arguments) <= 1:
        return [call(*a) for a in arguments]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(lambda a: call(*a), arguments))


def _latest_plan(path: Path) -> Path:
    """The plan file FD wrote: `path`, or for anytime searches the last of `path.1`, `path.2`, ..."""
    if path.is_file():
        return path
    numbered = sorted((p for p in path.parent.glob(path.name + ".*") if p.suffix[1:].isdigit()),
                      key=lambda p: int(p.suffix[1:]))
    if not numbered:
        raise OracleError(f"FD's search reported a plan but wrote no plan file {path}")
    for older in numbered[:-1]:
        older.unlink()
    return numbered[-1]


def removal_sets_adding(base: AbstractSet[int], candidates: Iterable[int]) -> list[frozenset[int]]:
    """The removal sets `base + {c}` for each candidate, in order."""
    return [frozenset(base) | {candidate} for candidate in candidates]
