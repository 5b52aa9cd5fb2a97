#! /usr/bin/env python3
"""Our Pareto frontier and the Stackelberg planner's, side by side, task by task, in one run.

  .venv/bin/python misc/benchmarks/stackelberg_frontier.py [--suite FAMILY[:PROBLEM] ...]
      [--time-limit 300] [--memory-limit 4096] [--no-peer] [--json OUT.json [--resume]]
      [--concurrent] [--interleave]

For each task, ours runs first, then the peer (Torralba et al. AAAI'21, built by
../shared/peers/stackelberg/build.sh; see stackelberg_peer.py), so both see the same machine state.
With --concurrent both run at once, each pinned to a core of its own (ours then plans with one job,
like the peer's single-threaded search), which halves a long sweep's wall clock on a 2-core machine.
--interleave takes the tasks round-robin over the families, so a stopped sweep covers all of them.
Ours is the user's command, `./robustness-curve.py DOMAIN PROBLEM --out DIR` (the Stackelberg task
detected, its leader actions the units, the frontier to the end); the peer runs its recommended
search. Both run in their own process group under the same wall-clock and memory limits, measured
the same way (wall time; peak resident memory of the whole process tree, FD's children included).
A frontier counts as complete only if the run says so (ours: `"complete": true` in frontier.json).
The table gives the time ratio ours/peer where both completed and whether the frontiers agree;
`--resume` skips tasks already in --json, so a long sweep can be continued.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import signal
import statistics
import sys
import tempfile
from dataclasses import asdict
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Sequence

from stackelberg_peer import (_exit_on_sigterm, _save, add_sweep_arguments, kill_live_groups, peer_script,
                              resumed_rows, run_command, run_peer, search_config, sweep_tasks, unfinished)

REPO = Path(__file__).resolve().parents[2]
OPEN_STATUS = {"out-of-memory": "memory", "timeout": "timeout", "gave-up": "error"}


def run_ours(domain: Path, problem: Path, time_limit: float, memory_mb: int,
             cpus: set[int] | None = None, extra: Sequence[str] = ()) -> dict[str, Any]:
    """`./robustness-curve.py` on one task under the limits (on `cpus`, with `extra` options): status,
    seconds, peak MB, frontier, and the planner that answered (planner=auto: the race's winner)."""
    with tempfile.TemporaryDirectory(prefix="stackelberg-ours-") as folder:
        cwd = Path(folder)
        # Our own time limit a little below the hard one, so an unfinished frontier is reported, not killed.
        command = [sys.executable, str(REPO / "robustness-curve.py"), str(domain.resolve()), str(problem.resolve()),
                   "--time-limit", str(max(1.0, time_limit - 5)), "--out", str(cwd / "out"), *extra]
        ended, returncode, seconds, peak_mb = run_command(command, cwd, time_limit, memory_mb, cpus)
        written, curve = cwd / "out" / "frontier.json", cwd / "out" / "curve.json"
        frontier, status, message, planner = None, ended, "", None
        if ended == "exited":
            if returncode == 0 and written.is_file():
                data = json.loads(written.read_text())
                planner = json.loads(curve.read_text()).get("planner") if curve.is_file() else None
                frontier = [{"budget": p["budget"], "optimum": p["optimum"]} for p in data["frontier"]]
                # an unfinished frontier says why; "memory" and "timeout" as for the peer's runs
                status = "complete" if data["complete"] else OPEN_STATUS.get(data.get("open_because"), "timeout")
            else:
                log = (cwd / "peer.log").read_text(errors="replace").strip().splitlines()
                status, message = "error", f"exit code {returncode}: {log[-1] if log else ''}"
    return {"status": status, "seconds": round(seconds, 2), "peak_mb": round(peak_mb, 1),
            "frontier": frontier, "returncode": returncode, "message": message, "planner": planner}


def run_both(domain: Path, problem: Path, args: argparse.Namespace, cores: list[int]) -> tuple[dict, dict | None]:
    """Ours and (unless --no-peer) the peer on one task: one after the other, or at once on two cores."""
    if args.no_peer:
        return run_ours(domain, problem, args.time_limit, args.memory_limit), None
    if not args.concurrent:
        ours = run_ours(domain, problem, args.time_limit, args.memory_limit)
        return ours, asdict(run_peer(domain, problem, args.time_limit, args.memory_limit))
    with ThreadPoolExecutor(2) as pool:
        ours = pool.submit(run_ours, domain, problem, args.time_limit, args.memory_limit, {cores[0]})
        peer = pool.submit(run_peer, domain, problem, args.time_limit, args.memory_limit, cpus={cores[1]})
        try:
            return ours.result(), asdict(peer.result())
        except BaseException:  # interrupted: stop both runs, so the threads end and the pool can close
            kill_live_groups()
            raise


def interleaved(tasks: list[tuple[str, Path, Path]]) -> list[tuple[str, Path, Path]]:
    """The tasks round-robin over their families, each family's problems in their own order."""
    families: dict[str, list] = {}
    for task in tasks:
        families.setdefault(task[0].split(":")[0], []).append(task)
    rounds = itertools.zip_longest(*families.values())
    return [task for round_ in rounds for task in round_ if task is not None]


def points(frontier: list[dict] | None) -> list[tuple[int, int | None]] | None:
    return None if frontier is None else [(p["budget"], p["optimum"]) for p in frontier]


def same_frontier(ours: dict, peer: dict | None) -> bool | None:
    """Whether two complete frontiers agree point by point (None: one of them is not complete)."""
    if not peer or ours["status"] != "complete" or peer["status"] != "complete":
        return None
    return points(ours["frontier"]) == points(peer["frontier"])


def cell(frontier: list[dict] | None) -> str:
    return " ".join(f"({b},{'inf' if c is None else c})" for b, c in points(frontier) or [])


def ratio(row: dict) -> float | None:
    peer = row.get("peer")
    if not peer or row["ours"]["status"] != "complete" or peer["status"] != "complete" or not peer["seconds"]:
        return None
    return row["ours"]["seconds"] / peer["seconds"]


def markdown(rows: Sequence[dict]) -> str:
    """One row per task, then coverage, ratios and memory in a summary."""
    lines = ["| task | ours | s | MB | peer | s | MB | ratio | same | frontier (budget, optimum) |",
             "|---|---|---:|---:|---|---:|---:|---:|---|---|"]
    for row in rows:
        ours, peer = row["ours"], row.get("peer") or {}
        value = ratio(row)
        lines.append(f"| {row['task']} | {ours['status']} | {ours['seconds']:.1f} | {ours['peak_mb']:.0f} | "
                     f"{peer.get('status', '-')} | {peer.get('seconds', '-')} | {peer.get('peak_mb', '-')} | "
                     f"{'-' if value is None else format(value, '.2f')} | {row['same_frontier']} | "
                     f"{cell(ours['frontier'] or peer.get('frontier'))} |")
    return "\n".join(lines) + "\n\n" + summary(rows)


def summary(rows: Sequence[dict]) -> str:
    """Coverage of both per family and overall, ratio statistics, disagreements, memory ratios."""
    families = sorted({row["task"].split(":")[0] for row in rows})
    lines = []
    for family in families + ["all"]:
        mine = [r for r in rows if family == "all" or r["task"].split(":")[0] == family]
        ours = sum(r["ours"]["status"] == "complete" for r in mine)
        peer = sum((r.get("peer") or {}).get("status") == "complete" for r in mine)
        lines.append(f"coverage {family}: ours {ours}/{len(mine)}, peer {peer}/{len(mine)}")
    ratios = [value for value in map(ratio, rows) if value is not None]
    if ratios:
        lines.append(f"time ratio ours/peer over {len(ratios)} tasks both completed: median "
                     f"{statistics.median(ratios):.2f}, max {max(ratios):.2f}, <= 1.0 on "
                     f"{sum(v <= 1.0 for v in ratios)}")
        memory = [r["ours"]["peak_mb"] / r["peer"]["peak_mb"] for r in rows if ratio(r) is not None]
        lines.append(f"peak memory ratio ours/peer: median {statistics.median(memory):.2f}, max {max(memory):.2f}")
    disagree = [r["task"] for r in rows if r["same_frontier"] is False]
    lines.append(f"frontiers compared: {sum(r['same_frontier'] is not None for r in rows)}, "
                 f"disagreeing: {len(disagree)} {' '.join(disagree)}".rstrip())
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_sweep_arguments(parser)
    parser.add_argument("--no-peer", action="store_true", help="run ours only")
    parser.add_argument("--concurrent", action="store_true",
                        help="run ours and the peer at once, each pinned to a core of its own")
    parser.add_argument("--interleave", action="store_true", help="take the tasks round-robin over the families")
    args = parser.parse_args(argv)
    root, tasks = sweep_tasks(parser, args)
    if args.interleave:
        tasks = interleaved(tasks)
    if not args.no_peer and not peer_script().is_file():
        parser.error(f"no Stackelberg peer at {peer_script()} (set STACKELBERG_PEER, or --no-peer)")
    cores = sorted(os.sched_getaffinity(0))
    if args.concurrent and (args.no_peer or len(cores) < 2):
        parser.error("--concurrent needs the peer and at least 2 cores")
    settings = {"time_limit": args.time_limit, "memory_limit_mb": args.memory_limit, "benchmarks": str(root),
                "peer": None if args.no_peer else str(peer_script()),
                "search": None if args.no_peer else search_config(),
                "concurrent": {"ours_core": cores[0], "peer_core": cores[1]} if args.concurrent else None}
    rows = resumed_rows(args)
    for name, domain, problem in unfinished(tasks, rows):
        ours, peer_run = run_both(domain, problem, args, cores)
        row: dict[str, Any] = {"task": name, "problem": str(problem), "ours": ours}
        if peer_run is not None:
            row["peer"] = peer_run
        row["same_frontier"] = same_frontier(row["ours"], row.get("peer"))
        rows.append(row)
        peer = row.get("peer") or {}
        print(f"{name}: ours {row['ours']['status']} {row['ours']['seconds']:.1f} s; peer "
              f"{peer.get('status', '-')} {peer.get('seconds', '-')} s; same {row['same_frontier']}",
              file=sys.stderr, flush=True)
        if args.json:
            _save(args.json, rows, settings)
    print(markdown(rows))
    return 0


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    sys.exit(main())
