"""misc/benchmarks/keep_solvable_summary.py: the comparison against bruteforce and the proved optimum."""

from __future__ import annotations

import sys

from conftest import REPO

sys.path.insert(0, str(REPO / "misc" / "benchmarks"))
from keep_solvable_summary import FIELDS, against_bruteforce  # noqa: E402


def row(method: str, problem: str, cost, attack_s: float, agent: str = "optimal", **extra) -> dict:
    base = {key: "" for key in FIELDS}
    base.update(domain="d", problem=problem, method=method, k="1", agent=agent, base_cost="10",
                cost="" if cost is None else str(cost), increase="" if cost is None else str(cost - 10),
                outcome="raised", attack_s=str(attack_s), solvable="yes")
    base.update({key: str(value) for key, value in extra.items()})
    return base


def test_against_bruteforce():
    rows = [row("bruteforce", "p1", 14, 10.0), row("bruteforce", "p2", 12, 4.0), row("bruteforce", "p3", 11, 1.0),
            row("window", "p1", 15, 1.0), row("window", "p2", 11, 1.0), row("window", "p3", None, 0.5),
            row("exact", "p1", 16, 2.0, exact_proved="True", exact_optimum="16"),
            row("exact", "p2", 12, 2.0, exact_proved="True", exact_optimum="12")]
    [header, _, line] = against_bruteforce(rows)
    assert header.startswith("| method | agent | attacks |")
    # p1 15 >= 14, p2 11 < 12 (p3: window found no plan, not compared); times 0.1, 0.25, 0.5: median 0.25;
    # over p1 and p2, where exact proved 6 and 2: window's increases 5 + 1 = 6 of 8
    assert line == "| window | optimal | 3 | 50 % (2) | 0.25 | 0.75 (2) |"
