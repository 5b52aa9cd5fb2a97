#! /usr/bin/env python3
"""keep=solvable on the paper domains: how much costlier can an attack make a task that stays solvable?

  .venv/bin/python misc/benchmarks/keep_solvable.py [--domains D ...] [--per-domain 3] [--max-k 4 | --k K ...]
      [--agent-limit 60] [--attack-limit 60] [--agents paper optimal] --tsv OUT.tsv [--md OUT.md]

For each domain, up to --per-domain instances (those the shared baseline sweep lists as solved by
the paper's agent, fastest first, or the smallest when it lists none; round by round: the first of
every domain, then the second, ...; a Stackelberg suite's tasks, stackelberg-aaai18/FAMILY, are measured
on the follower's task, the leader's actions being the units), each budget k = 1..K and each method (window, bruteforce,
random-plan, exact, window-printed = Algorithm 2 as printed, and any --variant; all with keep=solvable
and jobs=1), one attack on the in-memory task with a fresh --attack-limit
budget (not reused across k: with keep=solvable the first j removals of k=4 need not be what k=j
removes). Then each agent, by default the paper's (lazy greedy with h^FF and h^cea) and an optimal one
(astar(lmcut())), or lama-first (which solves openstacks), plans for the attacked task within --agent-limit;
the window methods attack once per agent, knowing its search (as the driver passes --search to them),
the others once for all. A row per attack and agent: the
unattacked and attacked cost, the outcome, whether the task stayed solvable (a witness or an agent's
plan exists; an agent proving it unsolvable breaks keep=solvable, printed loudly), attack seconds,
and exact's proof. Exact is skipped where the optimal agent does not solve the unattacked task, and
with --exact-stop at larger k once it did not prove a smaller one. Rows are appended to --tsv as
they come; a rerun skips the attacks already there. The Markdown summary (keep_solvable_summary.py)
is printed at the end and written to --md.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import csv
import io
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from keep_solvable_summary import FIELDS, read_rows, summary  # noqa: E402
from tasks import (AGENT, PAPER_DOMAINS, add_variants, domain_file, end_calls_on_signals,  # noqa: E402
                   smallest_problems, solved_instances, translate_task)

from adversarial_translate.adversary import attack as run  # noqa: E402
from adversarial_translate.adversary import stackelberg  # noqa: E402
from adversarial_translate.adversary.core.budget import Budget  # noqa: E402
from adversarial_translate.adversary.core.domain import read_domain  # noqa: E402
from adversarial_translate.adversary.oracle.fd_search import Oracle, PlanResult  # noqa: E402
from adversarial_translate.adversary.oracle.planner_config import PlannerConfig, from_text  # noqa: E402

# the agents that plan for the attacked task (--agents); exact needs "optimal" (its proofs are checked by it)
AGENTS = {"paper": lambda: PlannerConfig("paper", AGENT),
          "optimal": lambda: PlannerConfig("optimal", ("--search", "astar(lmcut())")),
          "lama-first": lambda: replace(from_text("lama-first"), name="lama-first")}  # solves openstacks
# The methods as users call them, with keep=solvable and one planner call at a time.
# window-printed is Algorithm 2 as printed (every match during the search, no relaxed damage check).
METHODS = {"window": "method=window,jobs=1", "window-printed": "method=window,select=first,damage=none,jobs=1",
           "bruteforce": "method=bruteforce,jobs=1", "random-plan": "method=random-plan,jobs=1",
           "exact": "method=exact"}


def instances(domain: str, count: int) -> list[Path]:
    """Up to `count` instances the paper's agent solves in the baseline sweep, fastest first; the
    `count` smallest when it solves none (openstacks), so the summary says why the domain is missing."""
    return solved_instances(domain, count) or smallest_problems(domain, count)


def outcome(base: float | None, result: PlanResult) -> str:
    """What the attack did to one agent: raised, same, lowered, unsolvable, or no-plan (gave up)."""
    if result.unsolvable:
        return "unsolvable"
    if not result.solved:
        return "no-plan"
    return "raised" if result.cost > base else "lowered" if result.cost < base else "same"


def agent_aware(method: str) -> bool:
    """Does the method read the agent's search (window: threat=auto mirrors a satisficing agent)?"""
    return "method=window" in METHODS[method]


def leader_operators(task) -> frozenset[int]:
    """A Stackelberg task's leader actions (fix_*): not the agent's; the attack takes them all out of the
    agent's task (its units are the follower actions each one disables), so every agent run goes without them."""
    return frozenset(stackelberg.leader_indices(task)) if stackelberg.is_stackelberg(task) else frozenset()


def attack_once(task, domain, method: str, k: int, limit: float,
                agent_search: tuple[str, ...] = AGENT) -> tuple[frozenset[int], dict]:
    """Attack a copy of `task` with `method` and budget `k` under keep=solvable, the agent's search
    `agent_search` known to it: removed indices (a Stackelberg task's leader actions among them), report."""
    leaders = leader_operators(task)
    if leaders:  # the attack makes the agent's task of it in place, variables and all
        attacked = copy.deepcopy(task)
    else:
        attacked = copy.copy(task)
        attacked.operators = list(task.operators)
    spec = run.parse(f"k={k},{METHODS[method]},keep=solvable,seed=0")
    with contextlib.redirect_stdout(io.StringIO()):
        report = run.attack(attacked, spec, Budget(limit), log=lambda line: None,
                            agent_search=list(agent_search), domain=domain)
    kept = {op.name for op in attacked.operators} if leaders else {id(op) for op in attacked.operators}
    removed = frozenset(i for i, op in enumerate(task.operators)
                        if (op.name if leaders else id(op)) not in kept)
    follower = removed - leaders
    if len(follower) != len(report["removed"]):
        raise RuntimeError(f"{method} k={k}: report names {len(report['removed'])} removals, "
                           f"the task lost {len(follower)} operators")
    return removed, report


def fmt(value) -> str:
    """A TSV cell: '' for None, integers without '.0', 'inf' for infinity."""
    if value is None:
        return ""
    if isinstance(value, float):
        return "inf" if math.isinf(value) else f"{value:g}"
    return str(value)


class Bench:
    """The measurement: agents' oracles per instance, rows appended to the TSV as they come."""

    def __init__(self, args: argparse.Namespace) -> None:
        self.args = args
        self.done = {(r["domain"], r["problem"], r["method"], r["k"]) for r in read_rows(args.tsv)}
        self.violations: list[str] = []
        self.attacks = 0

    def write(self, rows: list[dict]) -> None:
        new = not self.args.tsv.exists() or self.args.tsv.stat().st_size == 0
        with self.args.tsv.open("a", newline="") as out:
            writer = csv.writer(out, delimiter="\t", lineterminator="\n")
            if new:
                writer.writerow(FIELDS)
            for row in rows:
                writer.writerow([fmt(row.get(key)) for key in FIELDS])

    def todo(self, domain: str, problem: Path) -> list[tuple[str, int]]:
        budgets = self.args.k or range(1, self.args.max_k + 1)
        return [(m, k) for m in self.args.methods for k in budgets
                if (domain, problem.name, m, str(k)) not in self.done]

    def instance(self, domain: str, problem: Path) -> None:
        """Every pending attack on one problem, both agents on each attacked task."""
        todo = self.todo(domain, problem)
        if not todo:
            return
        task = translate_task(problem)
        info = read_domain(domain_file(problem))
        oracles = {name: Oracle(task, AGENTS[name](), Budget(None), jobs=1, call_time_cap=self.args.agent_limit)
                   for name in self.args.agents}
        try:
            leaders = leader_operators(task)
            base = {name: oracle.solve(leaders) for name, oracle in oracles.items()}
            print(f"{domain} {problem.name}: {len(task.operators)} operators; base "
                  + ", ".join(f"{n} {r.cost if r.solved else r.status} ({r.time_s:.1f}s)" for n, r in base.items()),
                  file=sys.stderr, flush=True)
            if not any(r.solved for r in base.values()):
                self.write([{"domain": domain, "problem": problem.name, "method": m, "k": k, "agent": name,
                             "base_status": base[name].status, "outcome": "skipped",
                             "note": "no agent solves the unattacked task"}
                            for m, k in todo for name in oracles])
                return
            exact_open = False
            for method, k in todo:
                optimal = "optimal" in base and base["optimal"].solved
                if method == "exact" and (not optimal or (exact_open and self.args.exact_stop)):
                    why = ("the optimal agent does not solve the unattacked task" if not optimal
                           else f"exact did not prove a smaller k within {self.args.attack_limit:g}s")
                    self.write([{"domain": domain, "problem": problem.name, "method": method, "k": k,
                                 "agent": name, "base_status": base[name].status, "base_cost": base[name].cost,
                                 "outcome": "skipped", "note": why} for name in oracles])
                    continue
                rows = self.measure(domain, problem, task, info, method, k, oracles, base)
                if method == "exact" and rows[0]["exact_proved"] is False:
                    exact_open = True
                self.write(rows)
        finally:
            for oracle in oracles.values():
                oracle.close()

    def measure(self, domain: str, problem: Path, task, info, method: str, k: int,
                oracles: dict[str, Oracle], base: dict[str, PlanResult]) -> list[dict]:
        """The attack and each agent on the attacked task: a row per agent. A method that reads the
        agent's search (agent_aware) attacks once per agent, knowing its search, as the driver passes
        --search to it; the others attack once for all."""
        # whose search each agent's row is attacked with: its own for agent_aware methods, if it solves the
        # unattacked task (else it is not run, and any attack gives its row); one for all otherwise
        solving = [name for name in oracles if base[name].solved]
        searches = {name: oracles[name if name in solving else solving[0]].planner.search_args
                    if agent_aware(method) else AGENT for name in oracles}
        attacks: dict[tuple[str, ...], tuple[frozenset[int], dict, float]] = {}
        for search in dict.fromkeys(searches.values()):
            start = time.monotonic()
            removed, report = attack_once(task, info, method, k, self.args.attack_limit, search)
            attacks[search] = removed, report, time.monotonic() - start
        skip = PlanResult("not-run", message="the agent does not solve the unattacked task")
        rows = []
        for name, oracle in oracles.items():
            removed, report, attack_s = attacks[searches[name]]
            result = oracle.solve(removed) if base[name].solved else skip
            rows.append(self.row(domain, problem, method, k, name, base[name], result, removed, report, attack_s))
        self.attacks += len(attacks)
        costs = ", ".join(f"{r['agent']} {fmt(r['base_cost'])}->{fmt(r['cost']) if r['status'] == 'solved' else r['status']}"
                          f" ({r['removed']} removed, {r['attack_s']}s)" for r in rows)
        proof = f", proved={rows[0]['exact_proved']}" if method == "exact" else ""
        print(f"[{self.attacks}] {domain} {problem.name} {method} k={k}: {costs}{proof}", file=sys.stderr, flush=True)
        return rows

    def row(self, domain: str, problem: Path, method: str, k: int, name: str, b: PlanResult, result: PlanResult,
            removed: frozenset[int], report: dict, attack_s: float) -> dict:
        """One agent on one attacked task; keep=solvable violations and exact mismatches printed loudly."""
        witness = report.get("witness_cost")
        solvable = "no" if result.unsolvable else "yes" if witness is not None or result.solved else "unknown"
        note = "; ".join(report.get("notes", []))
        if solvable != "yes":
            self.violations.append(f"{domain} {problem.name} {method} k={k} ({name}): solvable={solvable} "
                                   f"(agent {result.status}, witness {witness})")
            print(f"!!! keep=solvable VIOLATED: {self.violations[-1]}", file=sys.stderr, flush=True)
        exact = method == "exact"
        if exact and report.get("proved") and name == "optimal" and result.solved \
                and result.cost != report.get("optimum"):
            note = f"EXACT MISMATCH: optimum {report.get('optimum')} vs A* {result.cost}; " + note
            print(f"!!! {domain} {problem.name} exact k={k}: {note}", file=sys.stderr, flush=True)
        row = {"domain": domain, "problem": problem.name, "method": method, "k": k, "agent": name,
               "base_status": b.status, "base_cost": b.cost, "status": result.status, "cost": result.cost,
               "outcome": outcome(b.cost, result) if b.solved else "no-base", "solvable": solvable,
               "removed": len(report["removed"]), "removed_ops": " ".join(report["removed"]), "witness_cost": witness,
               "attack_s": round(attack_s, 2), "timed_out": report.get("timed_out"),
               "exact_proved": report.get("proved") if exact else None,
               "exact_optimum": report.get("optimum") if exact else None,
               "agent_s": round(result.time_s, 2), "note": note}
        if b.solved and result.solved:
            row["increase"] = result.cost - b.cost
            row["rel_increase"] = round((result.cost - b.cost) / b.cost, 4) if b.cost else None
        return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="+", default=list(PAPER_DOMAINS))
    parser.add_argument("--per-domain", type=int, default=3)
    parser.add_argument("--max-k", type=int, default=4)
    parser.add_argument("--k", type=int, nargs="+", default=None, metavar="K",
                        help="these budgets instead of 1..--max-k (transport's roads cost their length)")
    parser.add_argument("--agent-limit", type=float, default=60.0, help="seconds per agent run")
    parser.add_argument("--attack-limit", type=float, default=60.0, help="seconds per attack")
    parser.add_argument("--methods", nargs="+", default=list(METHODS), choices=list(METHODS))
    parser.add_argument("--agents", nargs="+", default=["paper", "optimal"], choices=list(AGENTS),
                        help="who plans for the attacked task (lama-first: for openstacks, which the paper's misses)")
    parser.add_argument("--variant", action="append", default=[], metavar="NAME=KEYS",
                        help="one more method to measure, e.g. window-verify1=method=window,verify=1,jobs=1")
    parser.add_argument("--exact-stop", action="store_true",
                        help="skip exact at larger k on an instance once it did not prove a smaller k")
    parser.add_argument("--tsv", type=Path, required=True, help="rows (appended; a rerun resumes)")
    parser.add_argument("--md", type=Path, default=None, help="Markdown summary")
    args = parser.parse_args()
    end_calls_on_signals()
    add_variants(parser, args.variant, METHODS, args.methods)
    start = time.monotonic()
    bench = Bench(args)
    chosen = {domain: instances(domain, args.per_domain) for domain in args.domains}
    for rank in range(args.per_domain):  # round by round, so a run stopped early stays balanced
        for domain in args.domains:
            if rank < len(chosen[domain]):
                bench.instance(domain, chosen[domain][rank])
    text = summary(read_rows(args.tsv))
    if args.md:
        args.md.write_text(text)
    print(text)
    print(f"{bench.attacks} attacks in {time.monotonic() - start:.0f}s", file=sys.stderr)
    if bench.violations:
        print(f"!!! {len(bench.violations)} keep=solvable violations:\n" + "\n".join(bench.violations),
              file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
