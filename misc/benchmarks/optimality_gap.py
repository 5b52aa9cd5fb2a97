#! /usr/bin/env python3
"""Optimality gap: how close do window, bruteforce and random-plan come to the optimal attack?

For each instance where `exact` proves the optimum within the limit, and k = 1..K, it takes each
method's removal set (the methods run as they do for users, on the same in-memory task) and
computes the optimal plan cost of the attacked task with FD's astar(lmcut()); it reports the
optimal cost increase of each method next to the optimum's, and how often each method makes
the task unsolvable when exact shows that this is possible.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
from pathlib import Path

from tasks import PAPER_DOMAINS, domain_file, smallest_problems, translate_task

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.core.domain import read_domain
from adversarial_translate.adversary.relaxed.interdiction import InterdictionSolver
from adversarial_translate.adversary.methods import METHODS
from adversarial_translate.adversary.core.method import AttackContext
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.attack import parse

METHOD_NAMES = ("window", "bruteforce", "random-plan")


def attacked_optimum(oracle: Oracle, removed: frozenset[int]) -> float | None:
    """Optimal cost of the task without `removed`; inf when unsolvable, None when unknown."""
    result = oracle.solve(removed)
    if result.unsolvable:
        return math.inf
    return result.cost if result.solved else None


def method_removals(task, method: str, k: int, domain, limit: float) -> frozenset[int]:
    spec = parse(f"k={k},method={method},seed=0")
    context = AttackContext(copy.copy(task), spec, Budget(limit), log=lambda line: None, domain=domain)
    return frozenset(METHODS[method]().attack(context).indices)


def increase(cost: float | None, base: float | None) -> float | None:
    """Optimal cost increase; inf when unsolvable; None when unknown (no cost, or no base cost)."""
    if cost is None or math.isinf(cost):
        return cost
    return None if base is None else cost - base


def measure(problem: Path, max_k: int, limit: float, method_limit: float) -> list[dict]:
    """Rows for every k whose optimum exact proves within `limit` seconds (a fresh budget per k).

    When the unattacked optimum is out of reach but exact proves unsolvability (a relaxed landmark),
    cost increases are unknown ("?") and only "unsolvable" can be compared."""
    task = translate_task(problem)
    domain = read_domain(str(domain_file(problem)))
    rows = []
    base, base_tried = None, False
    for k in range(1, max_k + 1):
        oracle = Oracle(task, from_text("astar(lmcut())"), Budget(limit), jobs=1)
        solver = InterdictionSolver(oracle)
        outcome = solver.best_removal(k)
        if base is None and solver.base_cost is not None:
            base = solver.base_cost
        oracle.close()
        if not outcome.proved or (base is None and not outcome.unsolvable):
            continue
        row = {"domain": problem.parent.name, "problem": problem.name, "k": k, "base": base,
               "optimum_increase": math.inf if outcome.unsolvable else outcome.cost - base}
        if base is None and not base_tried:  # a relaxed landmark answered without searching
            base_oracle = Oracle(task, from_text("astar(lmcut())"), Budget(limit), jobs=1)
            base_tried, cost = True, attacked_optimum(base_oracle, frozenset())
            base_oracle.close()
            base = None if cost is None or math.isinf(cost) else cost
            row["base"] = base
        check = Oracle(task, from_text("astar(lmcut())"), Budget(limit), jobs=2)
        for method in METHOD_NAMES:
            removed = method_removals(task, method, k, domain, method_limit)
            cost = attacked_optimum(check, removed)
            row[method] = increase(cost, base)
        check.close()
        rows.append(row)
    return rows


def fmt(value) -> str:
    if value is None:
        return "?"
    return "unsolvable" if math.isinf(value) else f"{value:+g}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="*", default=list(PAPER_DOMAINS))
    parser.add_argument("--instances", type=int, default=3)
    parser.add_argument("--max-k", type=int, default=3)
    parser.add_argument("--time-limit", type=float, default=300, help="seconds for exact per instance")
    parser.add_argument("--method-time-limit", type=float, default=60, help="seconds per heuristic attack")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    rows: list[dict] = []
    print("| domain | problem | k | optimum | window | bruteforce | random-plan |")
    print("|---|---|---|---|---|---|---|")
    for domain in args.domains:
        for problem in smallest_problems(domain, args.instances):
            for row in measure(problem, args.max_k, args.time_limit, args.method_time_limit):
                rows.append(row)
                print(f"| {row['domain']} | {row['problem']} | {row['k']} | {fmt(row['optimum_increase'])} | "
                      + " | ".join(fmt(row[m]) for m in METHOD_NAMES) + " |", flush=True)
                if args.json:
                    args.json.write_text(json.dumps(rows, indent=2, default=str))
    print()
    print("| method | mean gap to optimum (both solvable) | unsolvable when possible |")
    print("|---|---|---|")
    for method in METHOD_NAMES:
        gaps = [r["optimum_increase"] - r[method] for r in rows
                if r[method] is not None and not math.isinf(r["optimum_increase"]) and not math.isinf(r[method])]
        possible = [r for r in rows if math.isinf(r["optimum_increase"])]
        hit = sum(1 for r in possible if r[method] is not None and math.isinf(r[method]))
        mean = f"{sum(gaps) / len(gaps):.2f} over {len(gaps)}" if gaps else "-"
        print(f"| {method} | {mean} | {hit}/{len(possible)} |")


if __name__ == "__main__":
    main()
