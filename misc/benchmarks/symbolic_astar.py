#! /usr/bin/env python3
"""planner=symbolic: A* over the whole task's goal distances against the bidirectional search, same questions.

  .venv/bin/python misc/benchmarks/symbolic_astar.py [PROBLEM ...] [--questions 12] [--tsv OUT]

Per task (default: floortile p01-4-3-2, hiking ptesting-2-4-3, data-network p01, tetris p03-4 of the
shared benchmarks): the optimal plan, then the questions an attack asks first: the task minus each
operator of that plan, one at a time. Each question is asked of both searches through the oracle,
one call at a time; the figures are CPU seconds of the search processes (getrusage of the children and
what the symbolic servers report, so a loaded machine changes them less than wall-clock), the first
question (where A* also computes the goal distances) apart from the rest. The A* answers through the
oracle's servers (symbolic_servers.py), the bidirectional search a call per question, so the figures
include what the servers save. Both must give the same costs.
"""

from __future__ import annotations

import argparse
import dataclasses
import resource
import statistics
from pathlib import Path

from tasks import benchmarks_root, translate_task

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import SYMBOLIC, from_text

DEFAULT = ("floortile-opt14-strips/p01-4-3-2.pddl", "hiking-opt14-strips/ptesting-2-4-3.pddl",
           "data-network-opt18-strips/p01.pddl", "tetris-opt14-strips/p03-4.pddl")
COLUMNS = ("task", "questions", "first_astar_s", "first_bidir_s", "rest_astar_s", "rest_bidir_s",
           "median_ratio", "same_costs")


def children_cpu(oracle: Oracle) -> float:
    """CPU seconds of the search processes: those ended, and the oracle's symbolic servers still up."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime + sum(source() for source in oracle.budget.cpu_sources)


def timed(oracle: Oracle, questions: list[frozenset[int]]) -> tuple[list[float], list[float | None]]:
    """CPU seconds and cost (None: no plan) of each question, asked one at a time."""
    seconds, costs = [], []
    for removed in questions:
        before = children_cpu(oracle)
        result = oracle.solve(removed)
        seconds.append(children_cpu(oracle) - before)
        costs.append(result.cost if result.solved else None if result.unsolvable else result.status)
    return seconds, costs


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("problems", nargs="*", type=Path)
    parser.add_argument("--questions", type=int, default=12, help="single removals asked after the first question")
    parser.add_argument("--time-limit", type=float, default=600.0)
    parser.add_argument("--tsv", type=Path, default=None)
    args = parser.parse_args()
    problems = args.problems or [benchmarks_root() / name for name in DEFAULT]
    astar = from_text(SYMBOLIC)
    bidirectional = dataclasses.replace(astar, name="symbolic-bidirectional", whole_task=False)
    rows = ["\t".join(COLUMNS)]
    print(rows[0], flush=True)
    for problem in problems:
        task = translate_task(problem)
        first = Oracle(task, astar, Budget(args.time_limit), jobs=1)
        base = first.solve()
        first.close()
        if not base.solved:
            print(f"{problem}: no plan ({base.status})", flush=True)
            continue
        questions = [frozenset()] + [frozenset([op]) for op in sorted(set(base.plan))[:args.questions]]
        measured = {}
        for planner in (astar, bidirectional):
            oracle = Oracle(task, planner, Budget(args.time_limit), jobs=1)  # a fresh one: nothing cached
            measured[planner.name] = timed(oracle, questions)
            oracle.close()
        (a_s, a_cost), (b_s, b_cost) = measured[astar.name], measured[bidirectional.name]
        ratios = [a / b for a, b in zip(a_s[1:], b_s[1:]) if b > 0]
        row = (f"{problem.parent.name}/{problem.stem}", len(questions), f"{a_s[0]:.2f}", f"{b_s[0]:.2f}",
               f"{sum(a_s[1:]):.2f}", f"{sum(b_s[1:]):.2f}",
               f"{statistics.median(ratios):.2f}" if ratios else "-", a_cost == b_cost)
        rows.append("\t".join(map(str, row)))
        print(rows[-1], flush=True)
    if args.tsv:
        args.tsv.write_text("\n".join(rows) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
