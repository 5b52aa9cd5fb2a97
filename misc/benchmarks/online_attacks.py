#! /usr/bin/env python3
"""Online against offline: how much the online adversary hurts an executing agent, at the same budget.

  .venv/bin/python misc/benchmarks/online_attacks.py [--per-domain 2] [--stackelberg 2] [--k 1,2,3,4]
      [--keep any,solvable] [--threats informed,agent-heuristic,blackbox,blackbox-table]
      [--offline window,bruteforce]
      [--time-limit 60] [--agent paper|optimal] [--domains D,...] [--tsv OUT] [--markdown OUT]

The agent is the paper's (FD's lazy greedy search with h^FF and h^cea, preferred operators), or with
--agent optimal FD's A* with LM-cut, whose costs compare with `--offline exact`'s optimum. Tasks:
the fastest instances the shared baseline sweep lists as solved by it, --per-domain per paper domain,
and the first --stackelberg problems of each shared Stackelberg family (their leader actions are the
units, so the surface comes from the task). Each task is translated once; every run gets a copy.
Online: `mode=online` for each threat (`blackbox-table`: threat=blackbox,strategy=table, the online
window table instead of simulated re-plans). Offline: the method attacks first, then the agent plans once
on the attacked task. Success: the executed (or planned) cost rises, or the agent is left provably
without a plan; runs that hit the time limit (or whose agent gave up) are listed, not judged. The
mean cost increase is over the runs whose agent reached the goal.
"""

from __future__ import annotations

import argparse
import copy
import csv
import statistics
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tasks import AGENT, PAPER_DOMAINS, benchmarks_root, domain_file, solved_instances, translate_task  # noqa: E402

from adversarial_translate.adversary import attack  # noqa: E402
from adversarial_translate.adversary.core.budget import Budget  # noqa: E402
from adversarial_translate.adversary.core.domain import domain_info  # noqa: E402
from adversarial_translate.adversary.online import loop  # noqa: E402
from adversarial_translate.adversary.oracle.fd_search import Oracle  # noqa: E402
from adversarial_translate.adversary.oracle.planner_config import PlannerConfig  # noqa: E402
from adversarial_translate.benchmarks import family_folder, suite_problems  # noqa: E402
from adversarial_translate.errors import AdversaryError  # noqa: E402

OFFLINE = {"window": "", "bruteforce": ",method=bruteforce,planner-alias=lama-first,fallback=none,planner-time=10",
           "exact": ",method=exact"}
# --agent optimal: FD's A* with LM-cut, so executed costs compare with the exact offline optimum
AGENTS = {"paper": AGENT, "optimal": ("--search", "astar(lmcut())")}
STACKELBERG = ("nomystery-tc1", "nomystery-tc4", "transport-tc1", "transport-tc4")
FIELDS = ("suite", "problem", "approach", "keep", "k", "base_cost", "cost", "ending", "succeeded",
          "seconds", "adversary_s_per_step", "interventions")


def tasks(per_domain: int, per_family: int, domains: list[str] | None = None) -> list[tuple[str, Path]]:
    chosen = [(domain, problem) for domain in domains or PAPER_DOMAINS
              for problem in solved_instances(domain, per_domain)]
    root = benchmarks_root()
    for family in STACKELBERG if per_family else ():
        chosen += [(family, problem) for problem in suite_problems(family_folder(family, root))[:per_family]]
    return chosen


def online_row(task, problem: Path, spec: str, limit: float, agent: tuple[str, ...]) -> dict[str, Any]:
    start = time.monotonic()
    run = loop.run_online(copy.deepcopy(task), attack.parse(spec), Budget(limit), list(agent), log=lambda line: None,
                          pddl=(str(domain_file(problem)), str(problem)), domain=domain_info(domain_file(problem)))
    reached = run.ending == loop.GOAL
    return {"base_cost": run.base_cost, "cost": run.executed_cost if reached else None, "ending": run.ending,
            "seconds": round(time.monotonic() - start, 2), "interventions": len(run.interventions),
            "adversary_s_per_step": round(run.adversary_seconds / max(1, len(run.trajectory)), 4)}


def offline_row(task, problem: Path, spec: str, limit: float, base_cost: float,
                agent_search: tuple[str, ...]) -> dict[str, Any]:
    start = time.monotonic()
    attacked = copy.deepcopy(task)
    report = attack.attack(attacked, attack.parse(spec), Budget(limit), log=lambda line: None,
                           agent_search=list(agent_search), pddl=(str(domain_file(problem)), str(problem)))
    agent = Oracle(attacked, PlannerConfig("agent", agent_search), Budget(None), jobs=1, call_time_cap=limit)
    try:
        result = agent.solve()
    finally:
        agent.close()
    ending = "goal" if result.solved else result.status
    return {"base_cost": base_cost, "cost": result.cost if result.solved else None, "ending": ending,
            "seconds": round(time.monotonic() - start, 2), "interventions": len(report["removed"]),
            "adversary_s_per_step": None}


def _threat_keys(threat: str) -> str:
    """`blackbox-table` is the blackbox threat with the online window table (strategy=table)."""
    return "threat=blackbox,strategy=table" if threat == "blackbox-table" else f"threat={threat}"


def measure(args: argparse.Namespace) -> list[dict[str, Any]]:
    rows = []
    for suite, problem in tasks(args.per_domain, args.stackelberg, args.domains):
        task = translate_task(problem)
        base_cost = None
        for keep in args.keep:
            for k in args.k:
                approaches = [(f"online-{t}", f"k={k},mode=online,{_threat_keys(t)},keep={keep}") for t in args.threats]
                approaches += [(f"offline-{m}", f"k={k},keep={keep}{OFFLINE[m]}") for m in args.offline]
                for approach, spec in approaches:
                    try:
                        if approach.startswith("online"):
                            row = online_row(task, problem, spec, args.time_limit, AGENTS[args.agent])
                            base_cost = row["base_cost"] if base_cost is None else base_cost
                        else:
                            row = offline_row(task, problem, spec, args.time_limit, base_cost, AGENTS[args.agent])
                    except AdversaryError as error:
                        row = {"ending": f"error: {error}"}
                    row.update(suite=suite, problem=problem.name, approach=approach, keep=keep, k=k)
                    row["succeeded"] = succeeded(row)
                    rows.append(row)
                    print("\t".join(str(row.get(f, "")) for f in FIELDS), flush=True)
    return rows


def succeeded(row: dict[str, Any]) -> bool | None:
    """Cost rose, or the agent is provably stuck; None (not judged) when time or the agent's search ran
    out first, or the run failed."""
    if row.get("base_cost") is None or row["ending"] not in ("goal", "unsolvable"):
        return None
    return row["cost"] is None or row["cost"] > row["base_cost"]


def markdown(rows: list[dict[str, Any]]) -> str:
    """Per suite, keep, k and approach: success rate, mean cost increase, median seconds and s/step."""
    lines = ["| suite | keep | k | approach | tasks | success % | mean cost increase | median s | median adv. s/step |",
             "|---|---|---|---|---|---|---|---|---|"]
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row["suite"], row["keep"], row["k"], row["approach"]), []).append(row)
    for (suite, keep, k, approach), group in groups.items():
        judged = [r for r in group if r["succeeded"] is not None]
        rises = [r["cost"] - r["base_cost"] for r in judged if r["cost"] is not None]
        steps = [r["adversary_s_per_step"] for r in judged if r.get("adversary_s_per_step") is not None]
        rate = f"{100 * sum(r['succeeded'] for r in judged) / len(judged):.1f}" if judged else "-"
        rise = f"{statistics.mean(rises):.2f}" if rises else "-"
        seconds = f"{statistics.median(r['seconds'] for r in judged):.2f}" if judged else "-"
        per_step = f"{statistics.median(steps):.4f}" if steps else "-"
        lines.append(f"| {suite} | {keep} | {k} | {approach} | {len(judged)}/{len(group)} | {rate} | {rise} | "
                     f"{seconds} | {per_step} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-domain", type=int, default=2)
    parser.add_argument("--stackelberg", type=int, default=2, help="problems per Stackelberg family (0: none)")
    parser.add_argument("--k", type=lambda t: [int(x) for x in t.split(",")], default=[1, 2, 3, 4])
    parser.add_argument("--keep", type=lambda t: t.split(","), default=["any", "solvable"])
    parser.add_argument("--threats", type=lambda t: t.split(","), default=["informed", "agent-heuristic", "blackbox"])
    parser.add_argument("--offline", type=lambda t: [m for m in t.split(",") if m], default=["window", "bruteforce"])
    parser.add_argument("--time-limit", type=float, default=60.0, help="seconds per run (attack and agent)")
    parser.add_argument("--agent", choices=sorted(AGENTS), default="paper",
                        help="paper: lazy greedy h^FF/h^cea; optimal: A* with LM-cut (compare with --offline exact)")
    parser.add_argument("--domains", type=lambda t: t.split(","), default=None, help="paper domains to use")
    parser.add_argument("--tsv", type=Path)
    parser.add_argument("--markdown", type=Path)
    args = parser.parse_args(argv)
    print("\t".join(FIELDS), flush=True)
    rows = measure(args)
    if args.tsv:
        with args.tsv.open("w", newline="") as stream:
            writer = csv.DictWriter(stream, FIELDS, delimiter="\t", extrasaction="ignore")
            writer.writeheader()
            writer.writerows(rows)
    table = markdown(rows)
    print(table)
    if args.markdown:
        args.markdown.write_text(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
