#! /usr/bin/env python3
"""method=exact versus plan-based exhaustive branching (p^k optimal planner calls) at k = 2.

Branching is the paper's brute force generalized and exact: any removal set that raises the
optimal cost must hit the current optimal plan, so branch on each of its operators, k deep.
Both use FD's astar(lmcut()) through the same oracle code; both must find the same optimum.
Times under 0.1 ms count as 0.1 ms in the ratio; a branching timeout makes the ratio a lower bound.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from tasks import PAPER_DOMAINS, smallest_problems, translate_task

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.relaxed.interdiction import InterdictionSolver
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text


class OutOfTime(Exception):
    pass


def branching(oracle: Oracle, k: int, budget: Budget) -> float:
    def best(removed: frozenset[int], depth: int) -> float:
        if budget.expired():
            raise OutOfTime
        result = oracle.solve(removed)
        if result.unsolvable:
            return math.inf
        if not result.solved:
            raise OutOfTime
        value = result.cost
        if depth < k:
            for op in dict.fromkeys(result.plan):
                value = max(value, best(removed | {op}, depth + 1))
                if math.isinf(value):
                    break
        return value
    return best(frozenset(), 0)


def measure(problem: Path, k: int, limit: float) -> dict:
    task = translate_task(problem)
    row = {"domain": problem.parent.name, "problem": problem.name, "operators": len(task.operators)}
    planner = from_text("astar(lmcut())")
    budget = Budget(limit)
    oracle = Oracle(task, planner, budget, jobs=1)
    start = time.monotonic()
    solver = InterdictionSolver(oracle)
    outcome = solver.best_removal(k)
    row.update(exact_by_relaxed_landmark=bool(outcome.evidence)
               and outcome.evidence[-1]["by"] == "relaxed landmark",
               exact_s=round(time.monotonic() - start, 6), exact_calls=oracle.stats.calls,
               exact_proved=outcome.proved,
               exact_optimum="inf" if outcome.unsolvable and outcome.proved else outcome.cost)
    oracle.close()
    budget = Budget(limit)
    oracle = Oracle(task, planner, budget, jobs=1)
    start = time.monotonic()
    try:
        value = branching(oracle, k, budget)
        row.update(branching_optimum="inf" if math.isinf(value) else value, branching_done=True)
    except OutOfTime:
        row.update(branching_optimum=None, branching_done=False)
    row.update(branching_s=round(time.monotonic() - start, 4), branching_calls=oracle.stats.calls)
    oracle.close()
    if row["exact_proved"] and row["branching_done"]:
        row["same_optimum"] = row["exact_optimum"] == row["branching_optimum"]
    # When branching runs out of time, its time is a lower bound and so is the speedup.
    ratio = round(row["branching_s"] / max(row["exact_s"], 1e-4), 1)
    row["speedup"] = ratio if row["branching_done"] else f">{ratio}"
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="*", default=list(PAPER_DOMAINS))
    parser.add_argument("--instances", type=int, default=3)
    parser.add_argument("--k", type=int, default=2)
    parser.add_argument("--time-limit", type=float, default=300, help="seconds per method and task")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    rows = []
    print("| domain | problem | ops | exact s (calls) | branching s (calls) | speedup | optimum | same | by |")
    print("|---|---|---|---|---|---|---|---|---|")
    for domain in args.domains:
        for problem in smallest_problems(domain, args.instances):
            row = measure(problem, args.k, args.time_limit)
            rows.append(row)
            exact = f"{row['exact_s']} ({row['exact_calls']})" + ("" if row["exact_proved"] else " timeout")
            branch = f"{row['branching_s']} ({row['branching_calls']})" + ("" if row["branching_done"] else " timeout")
            print(f"| {row['domain']} | {row['problem']} | {row['operators']} | {exact} | {branch} | "
                  f"{row['speedup']}x | {row['exact_optimum']} | {row.get('same_optimum', '-')} | "
                  f"{'relaxed landmark' if row['exact_by_relaxed_landmark'] else 'plans + FD'} |", flush=True)
            if args.json:
                args.json.write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
