#! /usr/bin/env python3
"""Attack strength against the paper's agent: window vs random-plan vs bruteforce, k = 1..4.

  .venv/bin/python misc/benchmarks/window_strength.py [--per-domain 8] [--agent-limit 60] [--tsv OUT]

The agent is FD with `--evaluator hff=ff() --evaluator hcea=cea()
--search "lazy_greedy([hff, hcea], preferred=[hff, hcea])"`. Instances: the ones the shared
baseline sweep lists as solved by that configuration, fastest first, up to --per-domain per domain
(the unattacked agent is re-run here and instances it does not solve within the limit are skipped).
`--agent lama-first` attacks lama-first instead, on the smallest instances (it solves openstacks,
where the paper's agent solves none).
Each method attacks once with k=4; the agent then runs on the task minus the first j removals for
j = 1..4 (greedy bruteforce and window choose in order, so the first j are what k=j chooses).
Success: the agent's cost rises or it finds no plan; "unsolvable" (exit 11) and "no plan"
(gave up / time / memory) are counted apart. Mean cost increase is over still-solved tasks.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tasks import (AGENT, PAPER_DOMAINS, add_variants, domain_file, end_calls_on_signals,  # noqa: E402
                   smallest_problems, solved_instances, translate_task)

from adversarial_translate.adversary import attack as run  # noqa: E402
from adversarial_translate.adversary.core.budget import Budget  # noqa: E402
from adversarial_translate.adversary.core.domain import read_domain  # noqa: E402
from adversarial_translate.adversary.oracle.fd_search import Oracle  # noqa: E402
from adversarial_translate.adversary.oracle.planner_config import PlannerConfig, from_text  # noqa: E402

METHODS = {"window": "k=4", "random-plan": "k=4,method=random-plan,jobs=2",
           "bruteforce": "k=4,method=bruteforce,jobs=2,planner-alias=lama-first,fallback=none,planner-time=10"}
PAPER = {"barman-opt14-strips": 85.71, "floortile-opt14-strips": 95.00, "hiking-opt14-strips": 75.00,
         "tetris-opt14-strips": 70.59, "airport": 100.0, "openstacks-opt14-strips": 100.0,
         "data-network-opt18-strips": 41.67}


def outcome(base_cost: float, result) -> str:
    if result.unsolvable:
        return "unsolvable"
    if not result.solved:
        return "no-plan"
    return "raised" if result.cost > base_cost else ("lowered" if result.cost < base_cost else "same")


# The agents: the paper's (lazy greedy, h^FF and h^cea preferred) and lama-first, which solves openstacks.
AGENTS = {"paper": ("ffcea", AGENT), "lama-first": ("lama-first", ("--alias", "lama-first"))}


def agent_planner(name: str) -> PlannerConfig:
    label, args = AGENTS[name]
    return PlannerConfig(label, args) if args[0] != "--alias" else from_text(args[1])


def attack_instance(problem: Path, agent_limit: float, attack_limit: float, methods: list[str],
                    specs: dict[str, str] | None = None, agent_name: str = "paper") -> list[dict]:
    """Each method (a SPEC from `specs`, default METHODS) attacks once with its k; the agent plans with
    the first j removals, j = 1..4: a row per method and j."""
    specs = specs or METHODS
    planner = agent_planner(agent_name)
    task = translate_task(problem)
    domain = read_domain(domain_file(problem))
    agent = Oracle(task, planner, Budget(None), jobs=2, call_time_cap=agent_limit)
    rows = []
    try:
        base = agent.solve()
        if not base.solved:
            return [{"problem": problem.name, "skipped": base.status}]
        index = {op.name: i for i, op in enumerate(task.operators)}
        for method in methods:
            attacked = copy.copy(task)
            attacked.operators = list(task.operators)
            with contextlib.redirect_stdout(io.StringIO()):
                report = run.attack(attacked, run.parse(specs[method]), Budget(attack_limit),
                                    log=lambda line: None, agent_search=list(planner.search_args), domain=domain)
            removed = [index[name] for name in report["removed"]]
            prefixes = [frozenset(removed[:j]) for j in range(1, 5)]
            results = agent.solve_many(prefixes)
            for j, result in enumerate(results, 1):
                chosen = len(removed) >= j
                rows.append({"problem": problem.name, "method": method, "k": j, "removed": len(prefixes[j - 1]),
                             "base_cost": base.cost, "cost": result.cost,
                             "outcome": outcome(base.cost, result) if chosen or removed else "none-removed",
                             "attack_s": report["adversary_time_s"], "matches": report.get("matches")})
    finally:
        agent.close()
    return rows


def summarize(domain: str, rows: list[dict], methods: list[str]) -> list[str]:
    lines = []
    for method in methods:
        for k in range(1, 5):
            cell = [r for r in rows if r.get("method") == method and r["k"] == k]
            if not cell:
                continue
            success = [r for r in cell if r["outcome"] in ("raised", "unsolvable", "no-plan")]
            solved = [r for r in cell if r["cost"] is not None]
            increase = statistics.mean(r["cost"] - r["base_cost"] for r in solved) if solved else float("nan")
            lines.append(f"{domain}\t{method}\t{k}\t{len(cell)}\t{100 * len(success) / len(cell):.1f}\t"
                         f"{sum(r['outcome'] == 'unsolvable' for r in cell)}\t"
                         f"{sum(r['outcome'] == 'no-plan' for r in cell)}\t{increase:.2f}")
        upto = {r["problem"] for r in rows if r.get("method") == method
                and r["outcome"] in ("raised", "unsolvable", "no-plan")}
        attacked = {r["problem"] for r in rows if r.get("method") == method}
        if attacked:
            lines.append(f"{domain}\t{method}\tk<=4\t{len(attacked)}\t{100 * len(upto) / len(attacked):.1f}\t"
                         f"\t\tpaper {PAPER.get(domain, float('nan')):.2f}")
    return lines


def add_attack_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of an attack grid against the paper's agent (this script and window_generalization.py)."""
    parser.add_argument("--domains", nargs="+", default=list(PAPER_DOMAINS))
    parser.add_argument("--per-domain", type=int, default=8)
    parser.add_argument("--agent-limit", type=float, default=60.0)
    parser.add_argument("--attack-limit", type=float, default=60.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_attack_arguments(parser)
    parser.add_argument("--methods", nargs="+", default=list(METHODS), choices=list(METHODS))
    parser.add_argument("--agent", choices=list(AGENTS), default="paper",
                        help="the agent attacked: the paper's (its solved instances) or lama-first (the smallest)")
    parser.add_argument("--variant", action="append", default=[], metavar="NAME=SPEC",
                        help="one more attack, e.g. window-none=k=4,cut=none")
    parser.add_argument("--tsv", type=Path, default=None)
    args = parser.parse_args()
    end_calls_on_signals()
    add_variants(parser, args.variant, METHODS, args.methods)
    all_rows, summary = [], []
    for domain in args.domains:
        rows = []
        chosen = (solved_instances(domain, args.per_domain) if args.agent == "paper"
                  else smallest_problems(domain, args.per_domain))
        for problem in chosen:
            for row in attack_instance(problem, args.agent_limit, args.attack_limit, args.methods,
                                       agent_name=args.agent):
                row["domain"] = domain
                rows.append(row)
                print("\t".join(f"{key}={value}" for key, value in row.items()), flush=True)
        summary += summarize(domain, [r for r in rows if "method" in r], args.methods)
        all_rows += rows
    print("\ndomain\tmethod\tk\ttasks\tsuccess%\tunsolvable\tno-plan\tmean cost increase (solved)")
    print("\n".join(summary))
    if args.tsv:
        keys = ["domain", "problem", "method", "k", "removed", "base_cost", "cost", "outcome", "attack_s", "matches"]
        args.tsv.write_text("\t".join(keys) + "\n" + "\n".join(
            "\t".join(str(r.get(key, "")) for key in keys) for r in all_rows if "method" in r) + "\n")


if __name__ == "__main__":
    main()
