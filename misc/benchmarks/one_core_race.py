#! /usr/bin/env python3
"""planner=auto on one core: the race against each of its candidates alone, task by task.

  .venv/bin/python misc/benchmarks/one_core_race.py --suite FAMILY[:PROBLEM] ... [--time-limit 120]
      [--planners auto 'astar(lmcut())' ...] [--json OUT.json] [--resume]

Each run is the user's command `./robustness-curve.py DOMAIN PROBLEM [--planner P]` (the whole frontier),
pinned to one core as stackelberg_frontier.py --concurrent pins ours, so the race's candidates share that
core. With two cores or more, runs go at once, each on a core of its own. FAMILY is a folder under the
benchmarks root (a plain task: every operator removable at cost 1) or a Stackelberg suite
(stackelberg_peer.py's names). Per task: the seconds of planner=auto and the race's winner, of each
candidate alone, the fastest alone, and auto's seconds over the fastest's: what racing costs where the
candidates share one core. Complete frontiers must agree.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import queue
import signal
import statistics
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Sequence

from stackelberg_frontier import points, run_ours
from stackelberg_peer import _exit_on_sigterm, _save, add_sweep_arguments, resumed_rows, sweep_tasks, unfinished

from adversarial_translate.adversary.oracle.planner_config import portfolio_searches

AUTO = "auto"


def run_task(domain: Path, problem: Path, planners: Sequence[str], args: argparse.Namespace,
             cores: "queue.Queue[int]", pool: ThreadPoolExecutor) -> dict[str, dict[str, Any]]:
    """Every planner's run on one task, each on a free core."""
    def one(planner: str) -> dict[str, Any]:
        core = cores.get()
        try:
            extra = () if planner == AUTO else ("--planner", planner)
            return run_ours(domain, problem, args.time_limit, args.memory_limit, {core}, extra)
        finally:
            cores.put(core)
    futures = {planner: pool.submit(one, planner) for planner in planners}
    return {planner: future.result() for planner, future in futures.items()}


def fastest_alone(runs: dict[str, dict[str, Any]]) -> tuple[str, float] | None:
    """The candidate alone that completed the frontier first, and its seconds."""
    done = [(run["seconds"], planner) for planner, run in runs.items()
            if planner != AUTO and run["status"] == "complete"]
    return None if not done else min(done)[::-1]


def cost_of_racing(runs: dict[str, dict[str, Any]]) -> float | None:
    """planner=auto's seconds over the fastest candidate's alone (None: one of them did not complete)."""
    best, auto = fastest_alone(runs), runs.get(AUTO)
    if best is None or auto is None or auto["status"] != "complete" or not best[1]:
        return None
    return auto["seconds"] / best[1]


def disagreeing(runs: dict[str, dict[str, Any]]) -> bool:
    """Whether two complete frontiers of the task differ (a bug on one side)."""
    complete = {str(points(run["frontier"])) for run in runs.values() if run["status"] == "complete"}
    return len(complete) > 1


def markdown(rows: Sequence[dict[str, Any]], planners: Sequence[str]) -> str:
    alone = [p for p in planners if p != AUTO]
    lines = ["| task | auto s (winner) | " + " | ".join(f"{p} s" for p in alone) + " | fastest alone | auto / fastest |",
             "|---|---|" + "---:|" * len(alone) + "---|---:|"]
    for row in rows:
        runs = row["runs"]
        auto = runs.get(AUTO)
        auto_cell = "-" if auto is None else (f"{auto['seconds']:.2f} ({auto.get('planner') or '-'})"
                                              if auto["status"] == "complete" else auto["status"])
        cells = [f"{runs[p]['seconds']:.2f}" if runs[p]["status"] == "complete" else runs[p]["status"]
                 for p in alone]
        best, value = fastest_alone(runs), cost_of_racing(runs)
        lines.append(f"| {row['task']} | {auto_cell} | " + " | ".join(cells) + f" | {best[0] if best else '-'} | "
                     f"{'-' if value is None else format(value, '.2f')} |")
    values = [v for v in (cost_of_racing(row["runs"]) for row in rows) if v is not None]
    if values:
        lines += ["", f"auto / fastest alone over {len(values)} tasks: median {statistics.median(values):.2f}, "
                  f"geometric mean {math.exp(statistics.fmean(map(math.log, values))):.2f}, max {max(values):.2f}"]
    wins: dict[str, int] = {}
    for row in rows:
        best = fastest_alone(row["runs"])
        if best:
            wins[best[0]] = wins.get(best[0], 0) + 1
    lines.append("fastest alone: " + ", ".join(f"{p} {n}" for p, n in sorted(wins.items(), key=lambda w: -w[1])))
    bad = [row["task"] for row in rows if disagreeing(row["runs"])]
    lines.append(f"tasks whose complete frontiers disagree: {len(bad)} {' '.join(bad)}".rstrip())
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_sweep_arguments(parser)
    parser.set_defaults(time_limit=120)
    parser.add_argument("--planners", nargs="+", default=[AUTO, *portfolio_searches()],
                        help="auto (the race) and optimal FD searches (default: auto and the race's candidates)")
    args = parser.parse_args(argv)
    root, tasks = sweep_tasks(parser, args)
    cores: queue.Queue[int] = queue.Queue()
    for core in sorted(os.sched_getaffinity(0)):
        cores.put(core)
    settings = {"time_limit": args.time_limit, "memory_limit_mb": args.memory_limit, "benchmarks": str(root),
                "planners": args.planners, "cores": cores.qsize()}
    rows = resumed_rows(args)
    with ThreadPoolExecutor(cores.qsize()) as pool:
        for name, domain, problem in unfinished(tasks, rows):
            runs = run_task(domain, problem, args.planners, args, cores, pool)
            rows.append({"task": name, "problem": str(problem), "runs": runs})
            print(f"{name}: " + "; ".join(f"{p} {r['status']} {r['seconds']:.1f} s" for p, r in runs.items()),
                  file=sys.stderr, flush=True)
            if args.json:
                _save(args.json, rows, settings)
    print(markdown(rows, args.planners))
    return 0


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    sys.exit(main())
