#! /usr/bin/env python3
"""Run the Stackelberg planner (Torralba et al. AAAI'21), our strongest peer, on Stackelberg tasks.

The peer is built outside this repository (see /work/shared/peers/stackelberg/build.sh); this script
only runs it. Each run gets a fresh temporary working directory (the peer writes its intermediate
files and `pareto_frontier.json` there), a wall-clock limit and a memory limit, and is measured by
wall time and peak resident memory of its whole process tree (driver, translator, preprocessor,
search). The frontier becomes `[{"budget": B, "optimum": C}]`: with leader cost B the follower's
optimal cost is C (None: the leader can make the task unsolvable).

usage: stackelberg_peer.py --suite nomystery-tc1:prob25 transport-tc1 [--time-limit 300]
                           [--memory-limit 4096] [--json results.json] [--resume]

FAMILY is a folder under the benchmarks root or under its stackelberg-aaai18/, or a short name
(nomystery-tc1, transport-tc4, ...); PROBLEM is a problem file name with or without `.pddl`.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

# the Stackelberg families and their tasks (STACKELBERG_FOLDER is used by the tests through this module)
from adversarial_translate.benchmarks import SHORT_NAMES, STACKELBERG_FOLDER, benchmarks_root, suite_tasks  # noqa: F401

DEFAULT_PEER = Path("/work/peer-build/src/fast-downward.py")
DEFAULT_SEARCH_FILE = Path("/work/shared/peers/stackelberg/SEARCH")
# The peer writes C's INT_MAX as the follower's cost when no follower plan is left.
UNSOLVABLE = 2**31 - 1
# The peer driver's exit code for running out of memory (its translator and search use it).
PEER_OUT_OF_MEMORY = 6
# What the peer's search (and a Python translator) print when an allocation fails, lower-cased.
MEMORY_WORDS = ("memory limit has been reached", "failed to allocate memory", "bad_alloc", "memoryerror")
SHARED_SUITES = tuple(SHORT_NAMES)
POLL_SECONDS = 0.05
# Process groups started by run_command and not yet reaped, so a sweep that runs two at once
# (stackelberg_frontier.py --concurrent, one per thread) can stop both when it is interrupted.
LIVE_GROUPS: set[int] = set()

Frontier = list[dict[str, int | None]]


def parse_frontier(text: str) -> Frontier:
    """The peer's pareto_frontier.json as [{"budget", "optimum"}] by budget; None = unsolvable."""
    nodes = json.loads(text)
    if not isinstance(nodes, list):
        raise ValueError("the frontier is not a JSON list")
    frontier: Frontier = []
    for node in nodes:
        if not isinstance(node, dict):
            raise ValueError(f"frontier entry is not an object: {node!r}")
        costs = []
        for key in ("defender cost", "attacker cost"):
            value = node.get(key)
            if type(value) is not int or value < 0:
                raise ValueError(f"frontier entry needs a non-negative integer {key!r}: {node!r}")
            costs.append(value)
        budget, optimum = costs
        frontier.append({"budget": budget, "optimum": None if optimum == UNSOLVABLE else optimum})
    frontier.sort(key=lambda point: point["budget"])
    budgets = [point["budget"] for point in frontier]
    if len(set(budgets)) != len(budgets):
        raise ValueError(f"a budget appears twice in the frontier: {budgets}")
    return frontier


def optimum_at(frontier: Frontier, budget: int) -> int | None:
    """The follower's optimal cost when the leader may spend `budget`: the best point within it."""
    within = [point for point in frontier if point["budget"] <= budget]
    if not within:
        raise ValueError(f"the frontier has no point with budget <= {budget}")
    return within[-1]["optimum"]


def peer_script() -> Path:
    """The peer's fast-downward.py: $STACKELBERG_PEER, else the shared build location."""
    return Path(os.environ.get("STACKELBERG_PEER") or DEFAULT_PEER)


def search_config() -> str:
    """The recommended search configuration, read from $STACKELBERG_SEARCH or the shared SEARCH file."""
    path = Path(os.environ.get("STACKELBERG_SEARCH") or DEFAULT_SEARCH_FILE)
    return path.read_text().strip()


@dataclass
class PeerRun:
    """One peer run: status is complete, timeout, memory or error."""

    status: str
    seconds: float
    peak_mb: float
    frontier: Frontier | None
    returncode: int | None
    message: str = ""


def _group_rss_kb(group: int) -> int:
    """Resident memory (kB) of all live processes in process group `group`."""
    total = 0
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit():
            continue
        try:
            stat = Path(entry.path, "stat").read_text()
            fields = stat[stat.rindex(")") + 2:].split()  # after the command name, which may hold blanks
            if int(fields[2]) != group:
                continue
            for line in Path(entry.path, "status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1])
        except (OSError, ValueError, IndexError):
            continue  # the process ended while we looked
    return total


def _kill_group(group: int, sig: int = signal.SIGKILL) -> None:
    """Send `sig` to the process group we started, if any of it is left."""
    try:
        os.killpg(group, sig)
    except (ProcessLookupError, PermissionError):
        pass


def kill_live_groups() -> None:
    """Stop every process group run_command is still watching."""
    for group in list(LIVE_GROUPS):
        _kill_group(group)


def _prepare_child(megabytes: int, cpus: set[int] | None) -> Callable[[], None]:
    """For the child before it starts: at most `megabytes` of address space per process, on `cpus`."""
    def apply() -> None:
        limit = megabytes * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        if cpus:
            os.sched_setaffinity(0, cpus)
    return apply


def _reap(pid: int, group: int, block: bool = False) -> tuple[int, resource.struct_rusage] | None:
    """(wait status, resource usage of `pid` and its waited-for descendants) once `pid` ended.

    The ended leader is left a zombie until the rest of its group is killed, so its id, which names
    the group, cannot be taken by another process in the meantime.
    """
    if os.waitid(os.P_PID, pid, os.WEXITED | os.WNOWAIT | (0 if block else os.WNOHANG)) is None:
        return None
    _kill_group(group)  # leftovers of the tree, if any
    _, status, usage = os.wait4(pid, 0)
    return status, usage


def run_command(command: Sequence[str], cwd: Path, time_limit: float, memory_mb: int,
                cpus: set[int] | None = None) -> tuple[str, int | None, float, float]:
    """Run `command` in its own process group under both limits (on the cores `cpus`, if given).

    Returns (how it ended: exited / timeout / memory, exit code, seconds, peak MB). Memory is enforced
    twice: each process gets an address-space limit of `memory_mb`, and the whole group is killed when
    its summed resident memory exceeds it. The peak is the larger of the polled group sum and the
    kernel's max RSS over the waited-for process tree.
    """
    with open(cwd / "peer.log", "wb") as log:
        started = time.monotonic()
        process = subprocess.Popen(list(command), cwd=cwd, stdout=log, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL, start_new_session=True,
                                   preexec_fn=_prepare_child(memory_mb, cpus))
    group, ended, peak_kb = process.pid, "exited", 0
    LIVE_GROUPS.add(group)
    try:
        while True:
            reaped = _reap(process.pid, group)
            if reaped:
                break
            peak_kb = max(peak_kb, _group_rss_kb(group))
            if time.monotonic() - started > time_limit:
                ended = "timeout"
            elif peak_kb > memory_mb * 1024:
                ended = "memory"
            if ended != "exited":
                _kill_group(group, signal.SIGTERM)
                grace = time.monotonic() + 2
                while not reaped and time.monotonic() < grace:
                    time.sleep(POLL_SECONDS)
                    reaped = _reap(process.pid, group)
                if not reaped:
                    _kill_group(group)
                    reaped = _reap(process.pid, group, block=True)
                break
            time.sleep(POLL_SECONDS)
    except BaseException:  # interrupted (Ctrl-C, SIGTERM): the peer runs in its own session, so stop it here
        _kill_group(group)
        try:
            os.waitpid(process.pid, 0)
        except ChildProcessError:
            pass  # already reaped
        raise
    finally:
        LIVE_GROUPS.discard(group)
    status, usage = reaped
    seconds = time.monotonic() - started
    process.returncode = os.waitstatus_to_exitcode(status)
    peak_kb = max(peak_kb, usage.ru_maxrss)
    return ended, process.returncode, seconds, peak_kb / 1024


def _log_tail(cwd: Path, lines: int = 5) -> str:
    """The last lines of the run's output."""
    log = cwd / "peer.log"
    text = log.read_text(errors="replace") if log.exists() else ""
    return "\n".join(text.strip().splitlines()[-lines:])


def classify(ended: str, returncode: int | None, log_text: str,
             written: str | None) -> tuple[str, Frontier | None, str]:
    """The status, frontier and a note for one finished run (pure: from what the run left behind)."""
    if ended in ("timeout", "memory"):
        return ended, None, f"killed at the {ended} limit"
    if returncode == PEER_OUT_OF_MEMORY or any(word in log_text.lower() for word in MEMORY_WORDS):
        return "memory", None, f"exit code {returncode}, out of memory"
    if written is None:
        return "error", None, f"exit code {returncode}, no pareto_frontier.json"
    try:
        frontier = parse_frontier(written)
    except ValueError as error:
        return "error", None, f"exit code {returncode}, unreadable frontier: {error}"
    if returncode != 0:
        return "error", frontier, f"exit code {returncode} although a frontier was written"
    if not frontier or frontier[0]["budget"] != 0:
        return "error", frontier, "the frontier does not start at leader cost 0"
    return "complete", frontier, ""


def run_peer(domain: Path, problem: Path, time_limit: float = 300, memory_mb: int = 4096,
             peer: Path | None = None, search: str | None = None, python: str | None = None,
             cpus: set[int] | None = None) -> PeerRun:
    """Run the peer on one task in a fresh temporary directory (on `cpus`, if given) and read its frontier."""
    peer = peer or peer_script()
    if not peer.is_file():
        raise FileNotFoundError(f"no Stackelberg peer at {peer} (set STACKELBERG_PEER)")
    command = [python or sys.executable, str(peer), "--build", "release",
               str(Path(domain).resolve()), str(Path(problem).resolve()), "--search", search or search_config()]
    with tempfile.TemporaryDirectory(prefix="stackelberg-peer-") as folder:
        cwd = Path(folder)
        ended, returncode, seconds, peak_mb = run_command(command, cwd, time_limit, memory_mb, cpus)
        log_text = (cwd / "peer.log").read_text(errors="replace")
        written = cwd / "pareto_frontier.json"
        written_text = written.read_text() if written.is_file() else None
        status, frontier, note = classify(ended, returncode, log_text, written_text)
        if status == "error":
            note = f"{note}\n{_log_tail(cwd)}".strip()
    return PeerRun(status, round(seconds, 2), round(peak_mb, 1), frontier, returncode, note)


def frontier_text(frontier: Frontier | None) -> str:
    """A frontier in one cell: budget:optimum pairs, '-' for unsolvable."""
    if frontier is None:
        return ""
    return " ".join(f"{p['budget']}:{'-' if p['optimum'] is None else p['optimum']}" for p in frontier)


def markdown_table(results: Sequence[dict[str, Any]]) -> str:
    """Task, status, seconds, peak MB, frontier size and frontier, one row per run."""
    lines = ["| task | status | seconds | peak MB | frontier size | frontier (budget:optimum, - = unsolvable) |",
             "| --- | --- | ---: | ---: | ---: | --- |"]
    for row in results:
        frontier = row.get("frontier")
        size = "" if frontier is None else str(len(frontier))
        lines.append(f"| {row['task']} | {row['status']} | {row['seconds']:.1f} | {row['peak_mb']:.0f} | "
                     f"{size} | {frontier_text(frontier)} |")
    return "\n".join(lines)


def _save(path: Path, results: list[dict[str, Any]], settings: dict[str, Any]) -> None:
    """Write the results so far, replacing the file whole."""
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(json.dumps({"settings": settings, "tasks": results}, indent=1) + "\n")
    temporary.replace(path)


def _exit_on_sigterm(signum: int, frame: object) -> None:
    """SIGTERM as an exception, so the running peer is stopped and its temporary directory removed."""
    raise SystemExit(128 + signum)


def add_sweep_arguments(parser: argparse.ArgumentParser) -> None:
    """The options every sweep over Stackelberg tasks takes (this script and stackelberg_frontier.py)."""
    parser.add_argument("--suite", nargs="+", metavar="FAMILY[:PROBLEM]", default=list(SHARED_SUITES),
                        help="tasks to run (default: every task of the shared suites)")
    parser.add_argument("--time-limit", type=float, default=300, help="seconds of wall time per task and planner")
    parser.add_argument("--memory-limit", type=int, default=4096, help="MB per task and planner (4096)")
    parser.add_argument("--json", type=Path, help="write results here, updated after every task")
    parser.add_argument("--resume", action="store_true", help="keep the tasks already in --json and skip them")


def sweep_tasks(parser: argparse.ArgumentParser, args: argparse.Namespace) -> tuple[Path, list[tuple[str, Path, Path]]]:
    """The benchmarks root and the --suite tasks, after checking the sweep options (errors: parser.error)."""
    if args.time_limit <= 0 or args.memory_limit <= 0:
        parser.error("limits must be positive")
    if args.resume and not args.json:
        parser.error("--resume needs --json")
    root = benchmarks_root()
    if root is None:
        parser.error("benchmarks not found: set DOWNWARD_BENCHMARKS")
    try:
        return root, suite_tasks(args.suite, root)
    except ValueError as error:
        parser.error(str(error))


def resumed_rows(args: argparse.Namespace) -> list[dict[str, Any]]:
    """With --resume, the rows --json already holds (the sweep goes on after them)."""
    return json.loads(args.json.read_text())["tasks"] if args.resume and args.json.is_file() else []


def unfinished(tasks: list[tuple[str, Path, Path]], rows: list[dict[str, Any]]) -> list[tuple[str, Path, Path]]:
    done = {row["task"] for row in rows}
    return [task for task in tasks if task[0] not in done]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the peer on every task of --suite and print the Markdown table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_sweep_arguments(parser)
    parser.add_argument("--search", help="the peer's search configuration (default: the shared SEARCH file)")
    args = parser.parse_args(argv)
    root, tasks = sweep_tasks(parser, args)
    peer = peer_script()
    if not peer.is_file():
        parser.error(f"no Stackelberg peer at {peer} (set STACKELBERG_PEER)")
    search = args.search or search_config()
    settings = {"peer": str(peer), "search": search, "time_limit": args.time_limit,
                "memory_limit_mb": args.memory_limit, "benchmarks": str(root)}
    results = resumed_rows(args)
    for name, domain, problem in unfinished(tasks, results):
        run = run_peer(domain, problem, args.time_limit, args.memory_limit, peer, search)
        results.append({"task": name, "problem": str(problem), **asdict(run)})
        print(f"{name}: {run.status} in {run.seconds:.1f} s, {run.peak_mb:.0f} MB", file=sys.stderr, flush=True)
        if args.json:
            _save(args.json, results, settings)
    print(markdown_table(results))
    return 0


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    sys.exit(main())
