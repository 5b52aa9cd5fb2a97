#! /usr/bin/env python3
"""method=exact with keep=solvable, k = 1..3, on the smallest tasks of the paper domains: seconds and
planner calls, for one checkout or two side by side (before/after a change).

  .venv/bin/python misc/benchmarks/exact_speed.py [--repo DIR ...] [--per-domain 3] [--k 1 2 3]
      [--time-limit 120] [--tsv OUT.tsv]

Each run is the user's command in a fresh directory, `DIR/fast-downward.py --adversary
--translate ... --adversary method=exact,k=K,keep=solvable DOMAIN PROBLEM` with DIR's own virtual environment
(DIR/.venv), so an older checkout (a git worktree) runs its own code. Measured: wall seconds of the
whole command, the report's planner calls and whether the optimum was proved, and the optimum.
Checkouts must agree on every optimum both proved.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tasks import PAPER_DOMAINS, REPO, domain_file, end_calls_on_signals, smallest_problems


def run(repo: Path, problem: Path, k: int, limit: float) -> dict:
    """One exact attack through the driver of checkout `repo`."""
    spec = f"method=exact,k={k},keep=solvable"
    with tempfile.TemporaryDirectory(prefix="exact-speed-") as folder:
        command = [str(repo / ".venv" / "bin" / "python"), str(repo / "fast-downward.py"),
                   "--translate", "--translate-time-limit", f"{limit:g}", "--adversary", spec,
                   str(domain_file(problem)), str(problem)]
        start = time.monotonic()
        try:
            done = subprocess.run(command, cwd=folder, capture_output=True, text=True, timeout=limit + 60)
            code = done.returncode
        except subprocess.TimeoutExpired:
            code = None
        seconds = time.monotonic() - start
        report_file = Path(folder) / "adversary.json"
        report = json.loads(report_file.read_text()) if report_file.is_file() else {}
    proved = bool(report.get("proved"))
    evidence = report.get("evidence") or {}
    return {"seconds": round(seconds, 2), "exit": code, "proved": proved, "optimum": report.get("optimum"),
            "calls": evidence.get("planner_calls")}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repo", type=Path, nargs="+", default=[REPO], help="checkouts to compare (default: this one)")
    parser.add_argument("--per-domain", type=int, default=3)
    parser.add_argument("--k", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--time-limit", type=float, default=120.0, help="seconds per attack (FD's translate limit)")
    parser.add_argument("--tsv", type=Path)
    args = parser.parse_args()
    end_calls_on_signals()
    repos = [repo.resolve() for repo in args.repo]
    rows = []
    for domain in PAPER_DOMAINS:
        for problem in smallest_problems(domain, args.per_domain):
            for k in args.k:
                results = [run(repo, problem, k, args.time_limit) for repo in repos]
                rows.append({"domain": domain, "problem": problem.name, "k": k, "results": results})
                cells = "; ".join(f"{r['seconds']:.1f} s, {r['calls']} calls, proved {r['proved']}, "
                                  f"optimum {r['optimum']}" for r in results)
                print(f"{domain} {problem.name} k={k}: {cells}", file=sys.stderr, flush=True)
    header = ["domain", "problem", "k"] + [f"{name}{i}" for i in range(len(repos))
                                            for name in ("seconds", "calls", "proved", "optimum")]
    lines = ["\t".join(header)] + ["\t".join([r["domain"], r["problem"], str(r["k"])] + [
        str(x[key]) for x in r["results"] for key in ("seconds", "calls", "proved", "optimum")]) for r in rows]
    if args.tsv:
        args.tsv.write_text("\n".join(lines) + "\n")
    print("| checkout | attacks | proved | total s | median s | total planner calls |")
    print("|---|---:|---:|---:|---:|---:|")
    for index, repo in enumerate(repos):
        results = [r["results"][index] for r in rows]
        print(f"| {repo} | {len(results)} | {sum(x['proved'] for x in results)} | "
              f"{sum(x['seconds'] for x in results):.1f} | {statistics.median(x['seconds'] for x in results):.2f} | "
              f"{sum(x['calls'] or 0 for x in results)} |")
    both = [r for r in rows if all(x["proved"] for x in r["results"])]
    disagree = [r for r in both if len({json.dumps(x["optimum"]) for x in r["results"]}) > 1]
    print(f"\nproved by all checkouts: {len(both)}; optima disagreeing: {len(disagree)} "
          + " ".join(f"{r['domain']}:{r['problem']}:k={r['k']}" for r in disagree))
    return 1 if disagree else 0


if __name__ == "__main__":
    sys.exit(main())
