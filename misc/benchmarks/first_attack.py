#! /usr/bin/env python3
"""A first attack on a domain without a shipped table, against bruteforce on the same task.

  .venv/bin/python misc/benchmarks/first_attack.py [--domains D ...] [--per-domain 2] [--spec k=1,cut=none]
      [--time-limit 120] [--tsv OUT] [--hide-shipped]

--hide-shipped treats the paper domains as new (no shipped table), so a first attack builds one there
too: on the four new domains one removal cuts the goal off in the delete relaxation, and
build-time=auto builds nothing.

Per instance (the smallest by grounded operators), in-process: the window method with an empty
table cache (so the attack builds its table from tasks derived from the target, as a user's first
attack does), the same attack again (the table now cached), and `method=bruteforce` with the same k
on a translation of its own. For each: its attack seconds as the report counts them (the table build
included) and the optimal cost after its removals (FD's astar(lmcut()), so the two are compared on
what they do, not only on time). The ratio is the first attack's seconds over bruteforce's;
bruteforce gets the spec's threat-model keys (k, keep, surface, unit, ...). One untimed attack first
warms the process up (libraries loaded, the shipped tables indexed), so the first row pays for neither.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import os
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tasks import domain_file, smallest_problems, translate_task  # noqa: E402

from adversarial_translate.adversary import attack as run  # noqa: E402
from adversarial_translate.adversary.core.budget import Budget  # noqa: E402
from adversarial_translate.adversary.core.domain import read_domain  # noqa: E402
from adversarial_translate.adversary.oracle.fd_search import Oracle  # noqa: E402
from adversarial_translate.adversary.oracle.planner_config import from_text  # noqa: E402
from adversarial_translate.adversary.windows import table_lookup  # noqa: E402

NEW_DOMAINS = ("blocks", "gripper", "logistics00", "miconic")
SHARED_KEYS = ("k", "keep", "surface", "surface-file", "unit", "units-file", "format", "seed")  # bruteforce gets these
COLUMNS = ("domain", "problem", "operators", "first_s", "cached_s", "bruteforce_s", "ratio", "table",
           "cost_before", "cost_first", "cost_bruteforce")


def attacked(task, spec: str, limit: float, domain) -> tuple[dict, list[int]]:
    """The report of one attack (on a copy: attacks change their task) and the indices it removed."""
    copied = copy.copy(task)
    copied.operators = list(task.operators)
    with contextlib.redirect_stdout(io.StringIO()):
        report = run.attack(copied, run.parse(spec), Budget(limit), log=lambda line: None, domain=domain)
    names = set(report["removed"])
    return report, [i for i, op in enumerate(task.operators) if op.name in names]


def optimum(oracle: Oracle, removed: list[int]) -> float | None:
    """The optimal cost without `removed` (None: unsolvable or not solved)."""
    answer = oracle.solve(frozenset(removed))
    return answer.cost if answer.solved else None


def measure(problem: Path, spec: str, limit: float) -> dict:
    task = translate_task(problem)
    domain = read_domain(domain_file(problem))
    with tempfile.TemporaryDirectory() as cache:
        previous = os.environ.get("XDG_CACHE_HOME")
        os.environ["XDG_CACHE_HOME"] = cache  # an empty cache: the first attack builds its table
        try:
            first, first_removed = attacked(task, spec, limit, domain)
            cached, _ = attacked(task, spec, limit, domain)
        finally:
            if previous is None:
                os.environ.pop("XDG_CACHE_HOME")
            else:
                os.environ["XDG_CACHE_HOME"] = previous
    shared = [pair for pair in spec.split(",") if pair.partition("=")[0] in SHARED_KEYS]
    # on a translation of its own: per-task caches the window attacks filled would flatter it
    brute, brute_removed = attacked(translate_task(problem), ",".join(shared + ["method=bruteforce"]), limit, domain)
    oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=1, call_time_cap=limit)
    try:
        costs = [optimum(oracle, removed) for removed in ([], first_removed, brute_removed)]
    finally:
        oracle.close()
    return {"domain": problem.parent.name, "problem": problem.name, "operators": len(task.operators),
            "first_s": first["adversary_time_s"], "cached_s": cached["adversary_time_s"],
            "bruteforce_s": brute["adversary_time_s"],
            "ratio": round(first["adversary_time_s"] / max(brute["adversary_time_s"], 1e-3), 2),
            "table": first.get("table"), "cost_before": costs[0], "cost_first": costs[1],
            "cost_bruteforce": costs[2]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="+", default=list(NEW_DOMAINS))
    parser.add_argument("--per-domain", type=int, default=2)
    parser.add_argument("--spec", default="k=1,cut=none", help="the window attack's SPEC (bruteforce gets the same k)")
    parser.add_argument("--time-limit", type=float, default=120.0, help="budget per attack")
    parser.add_argument("--tsv", type=Path, default=None)
    parser.add_argument("--hide-shipped", action="store_true", help="ignore the shipped tables (every domain is new)")
    args = parser.parse_args()
    if args.hide_shipped:
        table_lookup.SHIPPED = Path(tempfile.mkdtemp())  # an empty directory: no shipped table is found
        table_lookup._shipped_index.cache_clear()
    rows = []
    print("\t".join(COLUMNS), flush=True)
    warmed = False
    for domain in args.domains:
        for problem in smallest_problems(domain, args.per_domain):
            if not warmed:  # the process's first attack loads libraries and indexes tables: not part of either
                warmed = True  # build-time=0: it builds and caches nothing
                attacked(translate_task(problem), "k=1,cut=none,build-time=0,method=window", args.time_limit,
                         read_domain(domain_file(problem)))
            row = measure(problem, args.spec, args.time_limit)
            rows.append(row)
            print("\t".join(str(row[c]) for c in COLUMNS), flush=True)
    if args.tsv:
        args.tsv.write_text("\n".join("\t".join(str(r[c]) for c in COLUMNS) for r in [dict(zip(COLUMNS, COLUMNS))] + rows) + "\n")
    if rows:
        print(f"# median first-attack / bruteforce seconds over {len(rows)} instances: "
              f"{statistics.median(r['ratio'] for r in rows):.2f}; worst {max(r['ratio'] for r in rows):.2f}")


if __name__ == "__main__":
    main()
