#! /usr/bin/env python3
"""Window attack speed: adversary search expansions/s per paper domain, and the window attack at
k=4 (with the shipped table) against FD's own translation time of the same instance.

  .venv/bin/python misc/benchmarks/window_speed.py [--per-domain 5] [--domains D ...] [--tsv OUT]

Per instance: translation time (FD's translator API: parse, normalize, ground, write-ready SAS
task), the attack's time as the report counts it, expansions/s of its search, and expansions/s of
each search/heuristic pair on the same task for a fixed number of expansions.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tasks import PAPER_DOMAINS, domain_file, smallest_problems, translate_task  # noqa: E402

from adversarial_translate.adversary import attack as run  # noqa: E402
from adversarial_translate.adversary.core.budget import Budget  # noqa: E402
from adversarial_translate.adversary.core.domain import read_domain  # noqa: E402
from adversarial_translate.adversary.windows.task_search import plan_with  # noqa: E402
from adversarial_translate.adversary.windows.task_view import TaskView  # noqa: E402

PAIRS = (("bfs", "blind"), ("astar", "goalcount"), ("astar", "add"), ("gbfs", "ff"))


def measure(problem: Path, expansions: int, time_limit: float, spec: str) -> dict:
    start = time.perf_counter()
    task = translate_task(problem)
    translate_s = time.perf_counter() - start
    domain = read_domain(domain_file(problem))
    row = {"problem": problem.name, "operators": len(task.operators), "translate_s": translate_s}
    attacked = copy.copy(task)
    attacked.operators = list(task.operators)
    with contextlib.redirect_stdout(io.StringIO()):
        report = run.attack(attacked, run.parse(spec), Budget(time_limit), log=lambda line: None,
                            domain=domain)
    row.update(attack_s=report["adversary_time_s"], matches=report["matches"], table=report["table"],
               cut=report.get("cut"),
               search=f"{report.get('search')}/{report.get('h')}",
               attack_exp_s=report.get("expansions_per_second", 0.0))
    for algorithm, heuristic in PAIRS:
        outcome = plan_with(TaskView(task), algorithm, heuristic, max_expansions=expansions)
        row[f"{algorithm}/{heuristic}"] = outcome.expansions_per_second
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="+", default=list(PAPER_DOMAINS))
    parser.add_argument("--per-domain", type=int, default=5)
    parser.add_argument("--expansions", type=int, default=1000)
    parser.add_argument("--time-limit", type=float, default=60.0, help="attack budget per instance")
    parser.add_argument("--tsv", type=Path, default=None)
    parser.add_argument("--spec", default="k=4", help="the --adversary SPEC timed (e.g. k=4,cut=none)")
    args = parser.parse_args()
    rows, ratios = [], []
    header = ["domain", "problem", "operators", "translate_s", "attack_s", "ratio", "matches", "table",
              "cut", "search", "attack_exp_s", *(f"{a}/{h}" for a, h in PAIRS)]
    print("\t".join(header), flush=True)
    summary = []
    for domain in args.domains:
        domain_rows = []
        for problem in smallest_problems(domain, args.per_domain):
            row = {"domain": domain, **measure(problem, args.expansions, args.time_limit, args.spec)}
            row["ratio"] = row["attack_s"] / row["translate_s"]
            ratios.append(row["ratio"])
            domain_rows.append(row)
            print("\t".join(f"{row[h]:.3f}" if isinstance(row[h], float) else str(row[h]) for h in header),
                  flush=True)
        rows += domain_rows
        summary.append((domain, statistics.median(r["ratio"] for r in domain_rows),
                        *(statistics.median(r[f"{a}/{h}"] for r in domain_rows) for a, h in PAIRS)))
    print("\n# per domain: median attack/translate ratio, median expansions/s per search/heuristic")
    print("domain\tratio\t" + "\t".join(f"{a}/{h}" for a, h in PAIRS))
    for domain, ratio, *speeds in summary:
        print(f"{domain}\t{ratio:.2f}\t" + "\t".join(f"{s:.0f}" for s in speeds))
    print(f"# median attack/translate ratio over all {len(ratios)} instances: {statistics.median(ratios):.2f}")
    if args.tsv:
        args.tsv.write_text("\t".join(header) + "\n" + "\n".join(
            "\t".join(str(r[h]) for h in header) for r in rows) + "\n")


if __name__ == "__main__":
    main()
