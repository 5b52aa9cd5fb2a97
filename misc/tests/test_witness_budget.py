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


def test_once_a_removal_is_undone_a_known_plan_that_fits_is_the_witness(monkeypatch):
    """Two units removed; the witness planner answers nothing (its budget is gone: "skipped"); the
    method's first re-plan avoids the first unit only. Undoing the second leaves that plan fitting, so
    the first removal stays (nomystery-tc8 prob29 k=2: both were undone, and the attack did nothing)."""
    from types import SimpleNamespace

    from adversarial_translate.adversary import witness
    from adversarial_translate.adversary.core.method import AttackResult, Removal
    from adversarial_translate.adversary.core.removal import RemovalModel, Unit
    from adversarial_translate.adversary.oracle.fd_search import PlanResult

    asked = []
    stub = SimpleNamespace(solve=lambda removed: asked.append(removed) or PlanResult("skipped"), close=lambda: None)
    monkeypatch.setattr(witness, "witness_oracle", lambda context, budget=None: stub)
    model = RemovalModel([Unit("road a", frozenset({0, 1})), Unit("road b", frozenset({2}))], 2, keep_solvable=True)
    operators = [SimpleNamespace(name=f"(drive {i})") for i in range(4)]
    context = SimpleNamespace(model=model, task=SimpleNamespace(operators=operators))
    result = AttackResult(removals=[Removal(0, "(drive 0)"), Removal(1, "(drive 1)"), Removal(2, "(drive 2)")],
                          units=[0, 1], plans=[((2, 3), 7.0)])
    keys = witness.keep_solvable(context, result, Budget(None))
    assert keys == {"witness_cost": 7.0, "witness": ["(drive 2)", "(drive 3)"]}
    assert result.units == [0] and [r.index for r in result.removals] == [0, 1]
    assert asked == [frozenset({0, 1, 2})]  # one question, then the known plan
    assert any("undid road b" in note for note in result.notes)
