"""`./make-robustness-suite.py`: attacked copies of benchmark suites, as PDDL, for any planner.

    ./make-robustness-suite.py SUITE... --k 1,2,3 [--spec KEYS] --out DIR [--jobs N]

SUITE is a downward-benchmarks folder, or a family name under DOWNWARD_BENCHMARKS (`gripper`,
`nomystery-tc1`). For every task and budget K, `DIR/<suite>-k<K>/` gets the attacked domain and
problem files under their original names and `manifest.json`. A rerun skips finished tasks.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import resource
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Iterator

from tqdm import tqdm

from ..benchmarks import benchmarks_root, domain_file, family_folder, suite_problems
from ..gc_tuning import collect_less_often
from ..errors import AdversaryError, ArgumentParser, OutputError, SpecError, UsageError, code, exit_on, option_type
from ..adversary.core.spec import non_negative_int, positive_float, positive_int
from ..export.suite_writer import MANIFEST, SuiteTask, attack_task, attacked_folder, write_manifest

PROG = "make-robustness-suite"


def budgets(text: str) -> tuple[int, ...]:
    """`1,2,3` -> (1, 2, 3): distinct budgets, each >= 0."""
    values = tuple(dict.fromkeys(non_negative_int(part) for part in text.split(",") if part.strip()))
    if not values:
        raise ValueError("expected budgets such as 1,2,3")
    return values


def _suite_folder(text: str) -> Path:
    path = Path(text)
    if path.is_dir():
        return path.resolve()
    root = benchmarks_root()
    try:
        if root is None:
            raise ValueError("no benchmarks directory (set DOWNWARD_BENCHMARKS)")
        return family_folder(text, root)
    except ValueError as error:
        raise UsageError(f"suite {text}: not a folder, and {error}") from None


def check_keys(keys: str) -> None:
    """The SPEC keys must parse with a budget; a SPEC's own k is the --k option's."""
    from ..adversary import attack

    if any(part.strip().startswith("k=") for part in keys.split(",")):
        raise SpecError("--spec: give the budgets with --k, not k=")
    attack.parse(",".join(filter(None, ["k=1", keys])))


def _check_out(out: Path, suites: list[Path], ks: tuple[int, ...], keys: str) -> None:
    """A folder made with other keys is not resumed into: its tasks would mix two attacks."""
    for suite in suites:
        for k in ks:
            manifest = attacked_folder(out, suite, k) / MANIFEST
            if manifest.is_file():
                try:
                    made_with = json.loads(manifest.read_text()).get("keys")
                except (ValueError, AttributeError, OSError):
                    raise UsageError(f"{manifest} is not a manifest of this command: use another --out") from None
                if made_with != keys:
                    raise UsageError(f"{manifest.parent} was made with --spec {made_with!r}, not {keys!r}: "
                                     f"use another --out")


def _limit_memory(mebibytes: int | None) -> None:
    """The address-space limit of this process (and the workers); a stricter hard limit set from
    outside (ulimit, Slurm) stays, since no process may raise its own hard limit."""
    if mebibytes is not None:
        limit = mebibytes * 1024 * 1024
        hard = resource.getrlimit(resource.RLIMIT_AS)[1]
        if hard != resource.RLIM_INFINITY:
            limit = min(limit, hard)
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def build_parser() -> argparse.ArgumentParser:
    parser = ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("suites", nargs="+", metavar="SUITE", help="benchmark folders or family names")
    parser.add_argument("--k", type=option_type(budgets), default=(1, 2, 3), metavar="K,K,...",
                        help="budgets (default 1,2,3)")
    parser.add_argument("--spec", default="", metavar="KEYS",
                        help="the SPEC without k: method, seed, threat-model keys (default: the default method)")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    parser.add_argument("--jobs", type=option_type(positive_int), default=1, help="tasks attacked side by side")
    parser.add_argument("--time-limit", type=option_type(positive_float), default=None,
                        help="seconds per attack (default: none)")
    parser.add_argument("--memory-limit", type=option_type(positive_int), default=None, metavar="MIB",
                        help="address space per worker, its planner calls included")
    parser.add_argument("--only", nargs="+", default=None, metavar="PROBLEM",
                        help="only these problems (file names) of each suite, e.g. for one Slurm task")
    return parser


def plan_tasks(args: argparse.Namespace) -> tuple[list[Path], list[SuiteTask]]:
    suites = list(dict.fromkeys(_suite_folder(text) for text in args.suites))
    tasks = []
    for suite in suites:
        problems = suite_problems(suite)
        if args.only:
            problems = [p for p in problems if p.name in args.only or p.stem in args.only]
        for problem in problems:
            try:
                domain_file(problem)
            except FileNotFoundError as error:
                raise UsageError(str(error)) from None
            tasks.append(SuiteTask(suite, problem, args.k, args.spec, args.out.resolve(), args.time_limit))
    if not tasks:
        raise UsageError("no problems in the given suites")
    return suites, tasks


def _attacked(todo: list[SuiteTask], args: argparse.Namespace) -> Iterator[tuple[SuiteTask, list[dict] | None]]:
    """Each task with its manifest entries (None: the attack died), as the tasks finish. One job runs here;
    more run in forked worker processes (fork, not spawn: spawn re-imports the caller's main module)."""
    if args.jobs == 1:
        _limit_memory(args.memory_limit)
        for task in todo:
            try:
                yield task, attack_task(task)
            except Exception as error:  # noqa: BLE001 (MemoryError included): one task, not the whole suite
                tqdm.write(f"{PROG}: {task.problem.name}: attack died: {type(error).__name__}", file=sys.stdout)
                yield task, None
        return
    context = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(args.jobs, mp_context=context, initializer=_limit_memory,
                             initargs=(args.memory_limit,)) as pool:
        futures = {pool.submit(attack_task, task): task for task in todo}
        for future in as_completed(futures):
            task = futures[future]
            try:
                yield task, future.result()
            except Exception as error:  # noqa: BLE001 (a worker killed or out of memory)
                tqdm.write(f"{PROG}: {task.problem.name}: worker died: {type(error).__name__}", file=sys.stdout)
                yield task, None


def run(args: argparse.Namespace) -> dict[str, int]:
    """Attack every unfinished task (in `--jobs` worker processes), then write the manifests."""
    check_keys(args.spec)
    suites, tasks = plan_tasks(args)
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"cannot create {args.out}: {error.strerror or error}") from None
    _check_out(args.out, suites, args.k, args.spec)
    todo = [task for task in tasks if not task.done()]
    started = time.monotonic()
    counts = {"tasks": len(tasks), "skipped": len(tasks) - len(todo), "attacks": 0, "errors": 0}
    with tqdm(total=len(todo), desc=PROG, unit="task", disable=None) as bar:
        for task, entries in _attacked(todo, args):
            if entries is None:  # the attack died (out of memory, killed, a bug): the task stays unfinished
                counts["errors"] += len(args.k)
                entries = []
            counts["attacks"] += len(entries)
            counts["errors"] += sum(e["status"] == "error" for e in entries)
            for entry in entries:  # on stdout: stderr gets one line in the end
                if entry["status"] == "error":
                    tqdm.write(f"{PROG}: {task.problem.name} k={entry['k']} failed: {entry['error']}", file=sys.stdout)
            bar.update()
    for suite in suites:
        for k in args.k:
            folder = attacked_folder(args.out, suite, k)
            if folder.is_dir():
                write_manifest(folder, suite, k, args.spec)
    counts["seconds"] = round(time.monotonic() - started, 1)
    print(f"{PROG}: {counts['tasks']} tasks x {len(args.k)} budgets: {counts['attacks']} attacks run, "
          f"{counts['skipped']} tasks already done, {counts['errors']} errors, {counts['seconds']} s; "
          f"suites in {args.out}")
    return counts


def main(argv: list[str] | None = None) -> None:
    args = build_parser().parse_args(argv)
    collect_less_often()
    try:
        counts = run(args)
    except AdversaryError as error:
        exit_on(error, PROG)
    if counts["errors"]:  # each failed attack said why on stdout and in its manifest entry
        print(f"{PROG}: {counts['errors']} of {counts['tasks'] * len(args.k)} attacks failed (see the manifests)",
              file=sys.stderr)
        sys.exit(code("DRIVER_CRITICAL_ERROR"))
