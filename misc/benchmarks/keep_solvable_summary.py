#! /usr/bin/env python3
"""The Markdown summary of a keep_solvable.py TSV: per domain, method, agent and k, and the gap to exact.

  .venv/bin/python misc/benchmarks/keep_solvable_summary.py ROWS.tsv [--md OUT.md]
"""

from __future__ import annotations

import argparse
import csv
import statistics
from pathlib import Path

FIELDS = ("domain", "problem", "method", "k", "agent", "base_status", "base_cost", "status", "cost",
          "outcome", "increase", "rel_increase", "solvable", "removed", "removed_ops", "witness_cost",
          "attack_s", "timed_out", "exact_proved", "exact_optimum", "agent_s", "note")
METHOD_ORDER = ("window", "window-printed", "bruteforce", "random-plan", "exact")
AGENT_ORDER = ("paper", "lama-first", "optimal")


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of a TSV written by keep_solvable.py (none when it does not exist yet)."""
    if not path.exists() or path.stat().st_size == 0:
        return []
    with path.open(newline="") as rows:
        return list(csv.DictReader(rows, delimiter="\t"))


def _order(values, preferred) -> list[str]:
    return [v for v in preferred if v in values] + sorted(v for v in values if v not in preferred)


def _mean(values: list[float], digits: int = 2) -> str:
    return f"{statistics.mean(values):+.{digits}f}" if values else "-"


def cell(rows: list[dict[str, str]]) -> list[str]:
    """tasks, success %, mean increase (abs, %), no-plan, lowered, median attack s, exact proved, violations."""
    tasks = [r for r in rows if r["outcome"] not in ("skipped", "no-base")]
    if not tasks:
        return []
    raised = sum(r["outcome"] == "raised" for r in tasks)
    solved = [r for r in tasks if r["increase"] != ""]
    relative = [100 * float(r["rel_increase"]) for r in solved if r["rel_increase"] != ""]
    attack = statistics.median(float(r["attack_s"]) for r in tasks)
    exact = [r for r in tasks if r["method"] == "exact"]
    proved = f"{sum(r['exact_proved'] == 'True' for r in exact)}/{len(exact)}" if exact else ""
    broken = sum(r["solvable"] != "yes" for r in tasks)
    return [str(len(tasks)), f"{100 * raised / len(tasks):.0f}", _mean([float(r["increase"]) for r in solved]),
            _mean(relative, 1), str(sum(r["outcome"] == "no-plan" for r in tasks)),
            str(sum(r["outcome"] == "lowered" for r in tasks)), f"{attack:.1f}", proved, str(broken)]


HEADER = ("| domain | method | agent | k | tasks | success % | mean increase | mean increase % | no plan "
          "| lowered | median attack s | exact proved | violations |")


def grid(rows: list[dict[str, str]], domains: list[str]) -> list[str]:
    """One line per domain, method, agent and k (domain 'all' pools the domains)."""
    lines = [HEADER, "|" + "---|" * (HEADER.count("|") - 1)]
    for domain in domains:
        mine = rows if domain == "all" else [r for r in rows if r["domain"] == domain]
        for method in _order({r["method"] for r in mine}, METHOD_ORDER):
            for agent in _order({r["agent"] for r in mine}, AGENT_ORDER):
                for k in sorted({r["k"] for r in mine}, key=int):
                    values = cell([r for r in mine if (r["method"], r["agent"], r["k"]) == (method, agent, k)])
                    if values:
                        lines.append(f"| {domain} | {method} | {agent} | {k} | " + " | ".join(values) + " |")
    return lines


def compact(rows: list[dict[str, str]], domains: list[str]) -> list[str]:
    """One line per domain, method and agent; per k: success %, mean increase (absolute, relative)."""
    ks = sorted({r["k"] for r in rows}, key=int)
    lines = ["| domain | method | agent | tasks | " + " | ".join(f"k={k}" for k in ks) + " |",
             "|---|---|---|---|" + "---|" * len(ks)]
    for domain in domains:
        mine = rows if domain == "all" else [r for r in rows if r["domain"] == domain]
        for method in _order({r["method"] for r in mine}, METHOD_ORDER):
            for agent in _order({r["agent"] for r in mine}, AGENT_ORDER):
                cells = [cell([r for r in mine if (r["method"], r["agent"], r["k"]) == (method, agent, k)])
                         for k in ks]
                if any(cells):
                    tasks = max(int(c[0]) for c in cells if c)
                    lines.append(f"| {domain} | {method} | {agent} | {tasks} | " + " | ".join(
                        f"{c[1]}% {c[2]} ({c[3]}%)" + (f" [{c[0]}]" if int(c[0]) < tasks else "") if c else "-"
                        for c in cells) + " |")
    return lines


def gaps(rows: list[dict[str, str]]) -> list[str]:
    """Per domain and k, over tasks where exact proved the optimum: each method's optimal-cost increase
    next to the optimum's (the optimal agent's cost after the method's removals)."""
    optimal = {(r["domain"], r["problem"], r["method"], r["k"]): r for r in rows if r["agent"] == "optimal"}
    proved = [r for key, r in optimal.items() if key[2] == "exact" and r["exact_proved"] == "True"
              and r["base_cost"] != ""]
    methods = [m for m in _order({r["method"] for r in rows}, METHOD_ORDER) if m != "exact"]
    lines = ["| domain | k | tasks | optimum increase | " + " | ".join(
        f"{m} increase | {m} gap | {m} = optimum" for m in methods) + " |",
        "|---|---|---|---|" + "---|---|---|" * len(methods)]
    keys = sorted({(r["domain"], r["k"]) for r in proved}, key=lambda dk: (dk[0], int(dk[1])))
    for domain, k in keys + [("all", str(k)) for k in sorted({r["k"] for r in proved}, key=int)]:
        mine = [r for r in proved if r["k"] == k and domain in ("all", r["domain"])]
        optimum = [float(r["exact_optimum"]) - float(r["base_cost"]) for r in mine]
        line = f"| {domain} | {k} | {len(mine)} | {_mean(optimum)} |"
        for method in methods:
            pairs = [(float(r["exact_optimum"]) - float(r["base_cost"]), optimal.get(key)) for r in mine
                     for key in [(r["domain"], r["problem"], method, k)]]
            pairs = [(best, other) for best, other in pairs if other is not None and other["increase"] != ""]
            line += (f" {_mean([float(o['increase']) for _, o in pairs])} |"
                     f" {_mean([best - float(o['increase']) for best, o in pairs])} |"
                     f" {sum(best == float(o['increase']) for best, o in pairs)}/{len(pairs)} |")
        lines.append(line)
    return lines


def against_bruteforce(rows: list[dict[str, str]]) -> list[str]:
    """Per method and agent, over attacks both it and bruteforce ran (task, k): how often its attacked
    cost is at least bruteforce's (both solved), the median ratio of attack seconds to bruteforce's, and
    its mean increase over the exact optimum's mean increase where exact proved it (optimal agent)."""
    index = {(r["domain"], r["problem"], r["method"], r["k"], r["agent"]): r for r in rows
             if r["outcome"] not in ("skipped", "no-base")}
    lines = ["| method | agent | attacks | cost >= bruteforce | median attack s / bruteforce's "
             "| increase / exact increase (tasks) |", "|---|---|---|---|---|---|"]
    methods = [m for m in _order({r["method"] for r in rows}, METHOD_ORDER) if m not in ("bruteforce", "exact")]
    for method in methods:
        for agent in _order({r["agent"] for r in rows}, AGENT_ORDER):
            pairs = [(r, index.get((d, p, "bruteforce", k, a))) for (d, p, m, k, a), r in index.items()
                     if m == method and a == agent]
            pairs = [(r, b) for r, b in pairs if b is not None]
            if not pairs:
                continue
            costs = [(r, b) for r, b in pairs if r["cost"] != "" and b["cost"] != ""]
            at_least = sum(float(r["cost"]) >= float(b["cost"]) for r, b in costs)
            times = [float(r["attack_s"]) / float(b["attack_s"]) for r, b in pairs if float(b["attack_s"]) > 0]
            exact = [(r, index.get((r["domain"], r["problem"], "exact", r["k"], agent))) for r, _ in pairs]
            exact = [(r, e) for r, e in exact if e is not None and e["exact_proved"] == "True"
                     and r["increase"] != "" and e["base_cost"] != ""]
            best = sum(float(e["exact_optimum"]) - float(e["base_cost"]) for _, e in exact)
            share = (f"{sum(float(r['increase']) for r, _ in exact) / best:.2f} ({len(exact)})" if best > 0
                     else f"- ({len(exact)})")
            lines.append(f"| {method} | {agent} | {len(pairs)} | "
                         f"{f'{100 * at_least / len(costs):.0f} %' if costs else '-'} ({len(costs)}) | "
                         f"{f'{statistics.median(times):.2f}' if times else '-'} | "
                         f"{share if agent == 'optimal' else '-'} |")
    return lines


def summary(rows: list[dict[str, str]]) -> str:
    """The whole Markdown summary."""
    domains = list(dict.fromkeys(r["domain"] for r in rows))
    skipped = sorted({(r["domain"], r["problem"], r["note"]) for r in rows if r["outcome"] == "skipped"})
    text = ["## keep=solvable: cost increase per domain, method, agent and k", "",
            "success % = the agent's plan cost rose (over tasks whose unattacked task the agent solved); "
            "mean increase over tasks the agent solved after the attack; no plan = the agent found none "
            "within its limit (the task is solvable); violations = attacked task not shown solvable.", ""]
    text += compact(rows, domains + ["all"])
    text += ["", "Each cell: success % mean increase (mean relative increase %) [tasks, when fewer]. Exact: the "
             "best set found, proved or not (proved counts below).", "",
             "## Per domain, method, agent and k", ""]
    text += grid(rows, domains + ["all"])
    text += ["", "## Gap to the proved optimum (optimal agent; gap = optimum increase - method's increase)", ""]
    text += gaps(rows)
    text += ["", "## Against bruteforce, and against the proved optimum", ""]
    text += against_bruteforce(rows)
    if skipped:
        text += ["", "## Skipped", ""] + [f"- {d} {p} ({note})" for d, p, note in
                                           sorted({(d, p, n) for d, p, n in skipped})]
    return "\n".join(text) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tsv", type=Path)
    parser.add_argument("--md", type=Path, default=None)
    args = parser.parse_args()
    text = summary(read_rows(args.tsv))
    if args.md:
        args.md.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
