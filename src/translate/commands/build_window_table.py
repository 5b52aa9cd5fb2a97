"""`build-window-table`: Algorithm 1 as a command (see README and src/translate/tables/README.md).

  build-window-table --domain DOMAIN.pddl (--problems P [P ...] | --derive-from PROBLEM)
      --out TABLE.json [--tasks N] [--window N] [--threshold T] [--keep W] [--jobs J] [--seed S]
      [--planner SEARCH] [--fallback SEARCH|none] [--planner-time S] [--goal-size G] [--time-limit S]
      [--search ALG --h HEURISTIC]

Bad input is one line on stderr and FD's input error exit codes (adversarial_translate.errors):
the driver's for bad options, the translator's for unusable PDDL or training tasks; the table is
written atomically, so never half-written.
Progress: a bar on stderr when it is a terminal, else a progress line on stdout every few seconds.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

from ..resources import available_cores
from ..gc_tuning import collect_less_often
from ..errors import AdversaryError, ArgumentParser, option_type, OutputError, TranslateError, UsageError, exit_on
from ..adversary.oracle import planner_config
from ..adversary.core.budget import Budget
from ..adversary.core.spec import integer, non_negative_int, positive_float, positive_int, window_size
from ..adversary.core.domain import read_domain
from ..adversary.windows.search_heuristics import HEURISTICS
from ..adversary.windows.task_search import ALGORITHMS
from ..adversary.online.tables import OnlineBuildParameters, build_online_table
from ..adversary.windows.table_builder import BuildParameters, build_table
from ..adversary.windows.training import derived_tasks, problem_tasks
from ..translation import is_trivially_unsolvable, translate
from ..adversary.windows.table import save

PROG = "build-window-table"


def parser() -> argparse.ArgumentParser:
    p = ArgumentParser(prog=PROG, description="Build a table of advantageous windows "
                "(the paper's Algorithm 1) for the window attack.")
    p.add_argument("--domain", required=True, type=Path)
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--problems", nargs="+", type=Path, metavar="P",
                        help="training problems: PDDL files and/or directories of them")
    source.add_argument("--derive-from", type=Path, metavar="PROBLEM",
                        help="derive simple training tasks from this problem (goal subsets, walks)")
    p.add_argument("--out", required=True, type=Path)
    p.add_argument("--tasks", type=option_type(positive_int), default=40, help="number of training tasks (40)")
    p.add_argument("--window", type=option_type(window_size), default=None,
                   help="states per window, n (4; with --online 3)")
    p.add_argument("--online", action="store_true",
                   help="an online table for mode=online,strategy=table: windows of an executing agent's last "
                        "steps whose next operator's removal hurt (planner default lama-first)")
    p.add_argument("--threshold", type=option_type(non_negative_int), default=1, help="minimum count to keep a window (1)")
    p.add_argument("--keep", type=option_type(positive_int), default=50, help="maximum windows kept (50)")
    p.add_argument("--jobs", type=option_type(positive_int), default=min(2, available_cores()),
                   help="parallel planner calls (2)")
    p.add_argument("--seed", type=option_type(integer), default=0)
    p.add_argument("--planner", default=None,
                   help=f"adversary's FD planner (search string or alias; {planner_config.DEFAULT_PLANNER})")
    p.add_argument("--fallback", default=planner_config.DEFAULT_FALLBACK,
                   help="planner for tasks the first one cannot solve in --planner-time, or 'none'")
    p.add_argument("--planner-time", "--call-time", dest="call_time", type=option_type(positive_float), default=2.0,
                   help="seconds per planner call (2; the SPEC key planner-time; --call-time is its old name)")
    p.add_argument("--goal-size", type=option_type(positive_int), default=3,
                   help="largest goal subset of derived tasks (3)")
    p.add_argument("--time-limit", type=option_type(positive_float), default=None, help="seconds for the whole build")
    p.add_argument("--search", choices=ALGORITHMS, default=None,
                   help="recommended adversary search for attacks with this table")
    p.add_argument("--h", choices=HEURISTICS, default=None, help="recommended adversary heuristic")
    p.add_argument("--quiet", action="store_true", help="no progress bar and no progress lines")
    return p


def _print_flushed(line: str) -> None:
    print(line, flush=True)


def _advance(bar: tqdm, done: int, status: str) -> None:
    """build_table reports tasks done so far; tqdm counts increments."""
    bar.set_postfix_str(status, refresh=False)
    bar.update(done - bar.n)


def main(argv: list[str] | None = None) -> None:
    args = parser().parse_args(argv)
    collect_less_often()
    try:
        build(args)
    except AdversaryError as error:
        exit_on(error, f"{PROG}: error")


def build(args: argparse.Namespace) -> None:
    """Train on the tasks the options name and write the table; raises AdversaryError."""
    if not args.domain.is_file():
        raise TranslateError(f"cannot read domain file {args.domain}: no such file")
    domain = read_domain(args.domain)
    online = OnlineBuildParameters()
    args.planner = args.planner or (online.planner if args.online else planner_config.DEFAULT_PLANNER)
    args.window = args.window or (online.window if args.online else 4)
    primary = planner_config.from_text(args.planner)
    fallback = None if args.fallback == "none" else planner_config.from_text(args.fallback)
    if args.out.parent and not args.out.parent.is_dir():
        raise UsageError(f"output directory {args.out.parent} does not exist")
    errors: list[str] = []
    if args.derive_from is not None:
        target = translate(args.domain, args.derive_from)
        if is_trivially_unsolvable(target):
            raise TranslateError(f"{args.derive_from}: the translator proved the task unsolvable; "
                                 "nothing to learn from")
        tasks = derived_tasks(target, args.tasks, args.goal_size, args.seed, args.derive_from.name)
        total = len(tasks)
    else:
        missing = [str(p) for p in args.problems if not p.exists()]
        if missing:
            raise TranslateError(f"no such problem file or directory: {missing[0]}")
        tasks = list(problem_tasks(args.domain, args.problems, args.tasks, args.seed, errors))
        total = len(tasks)
    if not tasks:
        detail = f" ({errors[0]})" if errors else ""
        raise TranslateError(f"no usable training task{detail}")
    if args.online:
        params = OnlineBuildParameters(tasks=args.tasks, window=args.window, keep=args.keep, seed=args.seed,
                                       planner=args.planner, call_time=args.call_time, jobs=args.jobs)
        table = build_online_table(tasks, total, domain, params, Budget(args.time_limit),
                                   log=None if args.quiet else _print_flushed)
        _save(table, args, errors)
        print(f"{PROG}: online table: {table.stats['windows_kept']} windows kept of {table.stats['windows_found']} "
              f"from {table.stats['damaging_steps']} damaging steps of {table.stats['tasks_used']} tasks in "
              f"{table.stats['build_seconds']}s -> {args.out}", file=sys.stderr)
        return
    params = BuildParameters(tasks=args.tasks, window=args.window, threshold=args.threshold,
                             keep=args.keep, seed=args.seed, planner=args.planner, fallback=args.fallback,
                             call_time=args.call_time, jobs=args.jobs,
                             source=f"derive-from {args.derive_from.name}" if args.derive_from
                             else "problems " + " ".join(p.name for p in args.problems))
    # disable=None: the bar only on a terminal; logs (stderr not a terminal) get progress lines instead.
    bar = tqdm(total=total, desc=PROG, unit="task", disable=True if args.quiet else None)
    log = None if args.quiet or not bar.disable else _print_flushed
    with bar:
        table = build_table(tasks, total, domain, params, primary, fallback, Budget(args.time_limit),
                            lambda done, _, status: _advance(bar, done, status), log=log)
    if args.search or args.h:
        table.attack = {key: value for key, value in (("search", args.search), ("h", args.h)) if value}
    _save(table, args, errors)
    stats = table.stats
    print(f"{PROG}: {stats['windows_kept']} windows kept of {stats['windows_found']} found "
          f"from {stats['tasks_used']} tasks {stats['outcomes']} in {stats['build_seconds']}s -> {args.out}",
          file=sys.stderr)
    if not table.entries:
        print(f"{PROG}: warning: the table is empty (no training task had a damaging operator "
              "that passed the threshold)", file=sys.stderr)


def _save(table, args: argparse.Namespace, errors: list[str]) -> None:
    table.stats["skipped_inputs"] = errors
    try:
        save(table, args.out)
    except OSError as error:
        raise OutputError(f"cannot write {args.out}: {error.strerror or error}") from None


if __name__ == "__main__":
    main()
