"""keep=solvable when the method uses its whole time budget: the witness search still gets time.

Found by misc/benchmarks/keep_solvable.py: exact with keep=solvable that ran out of time (data-network
p02, k=4, a few seconds) left the witness search no time; its skipped checks read as "no plan", and
every removal was undone (an attack of nothing, no witness). With planner=auto the method can also
overrun its own share (its parallel candidates charge CPU time together), so the witness search has
a share of its own.
"""

from __future__ import annotations

import copy

import pytest

from adversarial_translate.adversary.attack import attack, parse
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from conftest import benchmarks_root, check_report, translate


@pytest.fixture(scope="module")
def data_network():
    root = benchmarks_root()
    if root is None:
        pytest.skip("IPC benchmarks not found")
    folder = root / "data-network-opt18-strips"
    return translate(folder / "domain.pddl", folder / "p01.pddl")


def test_exact_out_of_time_keeps_its_removals_and_a_witness(data_network):
    task = copy.copy(data_network)
    task.operators = list(data_network.operators)
    report = check_report(attack(task, parse("k=3,method=exact,keep=solvable"), Budget(3.0), log=lambda line: None))
    if not report["timed_out"]:
        pytest.skip("exact proved k=3 within 3 s here: the budget was not used up")
    assert report["removed"], report["notes"]
    assert not any("undid" in note for note in report["notes"]), report["notes"]
    assert report["witness_cost"] is not None and report["witness"]
    oracle = Oracle(task, from_text("lama-first"), Budget(None), jobs=1)
    try:
        assert oracle.solve().solved  # the attacked task (operators already removed) has a plan
    finally:
        oracle.close()
    assert len(task.operators) == len(data_network.operators) - len(report["removed"])
