#! /usr/bin/env python3
"""bruteforce k=1: our in-memory attack versus a naive brute force that reruns FD's driver per candidate.

For the first N instances of each paper domain it measures FD's own translate time, our
`--translate --adversary k=1,method=bruteforce` wall time (the oracle streams modified tasks
to FD's search binary), and a naive brute force: one full `fast-downward.py` run (translate
and search) per plan operator, as `method=list` with that one operator. Both use the same
planner, so both must choose the same removal. Prints a Markdown table; `--json` saves rows.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tasks import PAPER_DOMAINS, REPO, domain_file, problems

OURS = [sys.executable, str(REPO / "fast-downward.py")]


def timed(cmd: list[str], cwd: Path, timeout: float) -> tuple[float, subprocess.CompletedProcess]:
    start = time.monotonic()
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    return time.monotonic() - start, done


def plan_cost(path: Path) -> float | None:
    if not path.exists():
        return None
    return float(path.read_text().strip().splitlines()[-1].split("=")[1].split()[0])


def planner_options(planner: str) -> tuple[list[str], list[str]]:
    """(driver options, component options) that run `planner` (an alias or a search string)."""
    return ([], ["--search", planner]) if "(" in planner else (["--alias", planner], [])


def measure(problem: Path, planner: str, jobs: int, timeout: float, reach: float) -> dict:
    domain = domain_file(problem)
    driver_opts, search_opts = planner_options(planner)
    work = Path(tempfile.mkdtemp(prefix="bf-bench-"))
    base_check = subprocess.run([*OURS, *driver_opts, "--search-time-limit", str(int(reach)),
                                 str(domain), str(problem), *search_opts], cwd=work,
                                capture_output=True, text=True, timeout=timeout)
    if base_check.returncode != 0:
        return {"domain": problem.parent.name, "problem": problem.name, "out_of_reach": True}
    translate_s, _ = timed([sys.executable, "-m", "fast_downward.translate", str(domain), str(problem),
                            "--sas-file", "fd.sas"], work, timeout)
    spec = f"k=1,method=bruteforce,jobs={jobs},fallback=none,planner={planner}"
    ours_s, done = timed([*OURS, "--translate", "--adversary", spec, str(domain), str(problem)], work, timeout)
    report = json.loads((work / "adversary.json").read_text())
    plan = [l for l in (work / "sas_plan").read_text().splitlines() if l.startswith("(")]
    naive_best, naive_cost, naive_s = None, None, 0.0
    for position, operator in enumerate(dict.fromkeys(plan)):
        seconds, run = timed([*OURS, "--adversary", f"k=1,method=list,ops={operator}",
                              "--plan-file", "naive_plan", "--adversary-report", "naive.json", *driver_opts,
                              str(domain), str(problem), *search_opts], work, timeout)
        naive_s += seconds
        cost = float("inf") if run.returncode == 11 else plan_cost(work / "naive_plan")
        if run.returncode not in (0, 11):
            cost = None
        if cost is not None and (naive_cost is None or cost > naive_cost):
            naive_best, naive_cost = operator, cost
        (work / "naive_plan").unlink(missing_ok=True)
    ours_best = report["removed"][0] if report["removed"] else None
    return {"domain": problem.parent.name, "problem": problem.name, "operators": report["operators_before"],
            "plan_length": len(plan), "translate_s": round(translate_s, 3), "ours_s": round(ours_s, 3),
            "ours_adversary_s": report["adversary_time_s"], "naive_s": round(naive_s, 3),
            "speedup": round(naive_s / ours_s, 1) if ours_s else None,
            "ours_removed": ours_best, "naive_removed": naive_best,
            "same_removal": ours_best == naive_best, "predicted_cost": report["removals"][0]["predicted_cost"]
            if report["removals"] else None, "naive_cost": naive_cost}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="*", default=list(PAPER_DOMAINS))
    parser.add_argument("--instances", type=int, default=3)
    parser.add_argument("--reach", type=float, default=60,
                        help="skip tasks whose plan the planner does not find within this many seconds")
    parser.add_argument("--planner", default="astar(lmcut())",
                        help="adversary's planner for both (FD alias or search string)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=600)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    planner_args = args.planner
    rows = []
    print("| domain | problem | ops | plan | FD translate s | ours s | naive s | speedup | same removal |")
    print("|---|---|---|---|---|---|---|---|---|")
    for domain in args.domains:
        for problem in problems(domain, args.instances):
            row = measure(problem, planner_args, args.jobs, args.timeout, args.reach)
            rows.append(row)
            if row.get("out_of_reach"):
                print(f"| {row['domain']} | {row['problem']} | planner finds no plan within {args.reach:g} s "
                      f"| | | | | | |", flush=True)
                continue
            print(f"| {row['domain']} | {row['problem']} | {row['operators']} | {row['plan_length']} | "
                  f"{row['translate_s']} | {row['ours_s']} | {row['naive_s']} | {row['speedup']}x | "
                  f"{row['same_removal']} |", flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
