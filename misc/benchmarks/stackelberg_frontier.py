#! /usr/bin/env python3
"""Our Pareto frontier on the shared Stackelberg suites, beside the Stackelberg planner's where it ran.

  .venv/bin/python misc/benchmarks/stackelberg_frontier.py [--suite FAMILY[:PROBLEM] ...] [--time-limit 300]
      [--peer RESULTS.json] [--json OUT.json]

Each task runs in a child process (translate, leader actions as units, the frontier with FD's
astar(lmcut()) as oracle) under the time limit; its wall time and the peak memory of it and its FD
calls are measured. `--peer` reads the results of the peer's sweep ({"tasks": [{"problem", "status",
"seconds", "peak_mb", "frontier"}, ...]}) and adds the peer's time, the ratio ours/peer
and whether the frontiers agree.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

from tasks import benchmarks_root

FAMILIES = ("aaai18-no-mystery-robustness-rs42-tc1", "aaai18-no-mystery-robustness-rs42-tc2",
            "aaai18-no-mystery-robustness-rs42-tc4", "aaai18-no-mystery-robustness-rs42-tc8",
            "aaai18-transport-opt14-strips-robustness-rs42-tc1", "aaai18-transport-opt14-strips-robustness-rs42-tc4")
CHILD = """
import json, sys
from adversarial_translate.translation import translate
from adversarial_translate.adversary import threat_model
from adversarial_translate.adversary.attack import parse
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.relaxed.frontier import frontier
from adversarial_translate.adversary.relaxed.interdiction import InterdictionSolver
task = translate(sys.argv[1], sys.argv[2])
model = threat_model.build(task, parse("k=0,method=exact"))
model.budget = sum(model.costs)
oracle = Oracle(task, from_text("astar(lmcut())"), Budget(float(sys.argv[3])), jobs=1)
found = frontier(InterdictionSolver(oracle, model=model), model.budget)
oracle.close()
print(json.dumps({"complete": found.complete, "units": len(model.units),
                  "frontier": [{"budget": p["budget"], "optimum": p["optimum"]} for p in found.points]}))
"""


def tasks(suite: list[str]) -> list[Path]:
    base = benchmarks_root() / "stackelberg-aaai18"
    found = []
    for entry in suite:
        family, _, problem = entry.partition(":")
        folder = base / family
        found += [folder / problem] if problem else sorted(p for p in folder.glob("*.pddl") if p.name != "domain.pddl")
    return found


def run(problem: Path, limit: float) -> dict:
    start = time.monotonic()
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    try:
        done = subprocess.run([sys.executable, "-c", CHILD, str(problem.parent / "domain.pddl"), str(problem),
                               str(limit)], capture_output=True, text=True, timeout=limit + 30)
        out = json.loads(done.stdout.strip().splitlines()[-1]) if done.returncode == 0 else None
        status = ("complete" if out["complete"] else "timeout") if out else f"error {done.returncode}"
    except subprocess.TimeoutExpired:
        out, status = None, "timeout"
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return {"task": f"{problem.parent.name}:{problem.name}", "status": status,
            "seconds": round(time.monotonic() - start, 2),
            "peak_mb": round(max(peak, before) / 1024, 1),  # the largest child so far (a bound, not per task)
            "frontier": out["frontier"] if out else None, "units": out["units"] if out else None}


def same(ours: list[dict] | None, theirs: list[dict] | None) -> bool | None:
    if ours is None or theirs is None:
        return None
    return [(p["budget"], p["optimum"]) for p in ours] == [(p["budget"], p["optimum"]) for p in theirs]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", nargs="*", default=list(FAMILIES))
    parser.add_argument("--time-limit", type=float, default=300.0)
    parser.add_argument("--peer", type=Path, default=None)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    data = json.loads(args.peer.read_text()) if args.peer and args.peer.is_file() else []
    peer = {str(Path(row["problem"]).resolve()): row for row in (data["tasks"] if isinstance(data, dict) else data)}
    rows = []
    print("| task | units | ours | s | peer | peer s | ratio | same frontier | frontier (budget, optimum) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for problem in tasks(args.suite):
        row = run(problem, args.time_limit)
        theirs = peer.get(str(problem.resolve()), {})
        row.update(peer_status=theirs.get("status"), peer_seconds=theirs.get("seconds"),
                   same_frontier=same(row["frontier"], theirs.get("frontier")))
        ratio = (f"{row['seconds'] / theirs['seconds']:.2f}" if theirs.get("status") == "complete"
                 and row["status"] == "complete" and theirs.get("seconds") else "-")
        points = " ".join(f"({p['budget']},{'inf' if p['optimum'] is None else format(p['optimum'], 'g')})"
                          for p in row["frontier"] or [])
        print(f"| {row['task']} | {row['units']} | {row['status']} | {row['seconds']} | {row['peer_status'] or '-'} | "
              f"{row['peer_seconds'] or '-'} | {ratio} | {row['same_frontier']} | {points} |", flush=True)
        rows.append(row)
    done = sum(r["status"] == "complete" for r in rows)
    print(f"\ncoverage: ours {done}/{len(rows)}"
          + (f", peer {sum(r['peer_status'] == 'complete' for r in rows)}/{len(rows)}" if peer else ""))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
