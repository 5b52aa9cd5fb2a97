"""unit=fact and facts in units files (adversary/static_facts.py) against exhaustive enumeration.

The road map misc/tests/tasks/roads.pddl has static facts (connected ?from ?to) and (truck ?t); every
set of fact units within the budget is searched optimally, the exact method must find the best, and
the other methods must keep the contract (within the budget and the surface, keep=solvable honoured).
"""

from __future__ import annotations

import copy
import json
import math
import subprocess
import sys

import pytest

from adversarial_translate.adversary.static_facts import read_static_facts
from adversarial_translate.errors import SpecError
from conftest import REPO, translate
from test_threat_model import assert_contract, enumerate_best, model_of, run_exact

TASKS = REPO / "misc" / "tests" / "tasks"
ROADS = (TASKS / "roads-domain.pddl", TASKS / "roads.pddl")
ROAD_UNITS = TASKS / "roads-units.json"  # roads closed both ways, with costs; the truck itself is dear
MIXED_UNITS = TASKS / "roads-mixed-units.json"  # operator patterns and facts in one unit: the union


@pytest.fixture(scope="module")
def roads():
    return translate(*ROADS)


def test_static_facts_and_the_operators_that_need_them(roads):
    names = [op.name for op in roads.operators]
    static = read_static_facts(ROADS, names)
    assert static.static == {"connected", "truck"} and len(static.facts) == 15
    assert {names[i] for i in static.needs["(connected a b)"]} == {"(drive t1 a b)"}
    assert static.needs["(truck t1)"] == frozenset(range(len(names)))
    _, model = model_of(roads, "k=1,method=exact,unit=fact", ROADS)
    assert model.kind == "fact" and len(model.units) == 15 and all(u.cost == 1 for u in model.units)
    _, model = model_of(roads, "k=1,method=exact,unit=fact,surface=(connected a *)", ROADS)
    assert [u.facts for u in model.units] == [("(connected a b)",), ("(connected a c)",), ("(connected a d)",)]


def test_only_positive_top_level_conjuncts_count(tmp_path):
    """Static atoms under or, not, forall, in effect conditions or in axioms do not make a fact needed;
    a constant of the schema stays as it is; a derived predicate is not a static fact."""
    (tmp_path / "d.pddl").write_text("""(define (domain cons) (:requirements :adl :derived-predicates)
      (:constants hub)
      (:predicates (p ?x) (q ?x) (s ?x) (link ?x ?y) (done ?x) (ready ?x))
      (:derived (ready ?x) (q ?x))
      (:action go :parameters (?x)
        :precondition (and (p ?x) (link ?x hub) (or (q ?x) (done hub)) (not (s ?x))
                           (forall (?y) (imply (s ?y) (q ?y))) (ready ?x))
        :effect (and (done ?x) (when (q hub) (done hub)))))""")
    (tmp_path / "p.pddl").write_text("""(define (problem cons1) (:domain cons) (:objects a b c)
      (:init (p a) (p b) (q a) (q b) (q c) (s c) (link a hub) (link b hub)) (:goal (and (done a) (done b))))""")
    files = (tmp_path / "d.pddl", tmp_path / "p.pddl")
    task = translate(*files)
    _, model = model_of(task, "k=1,method=exact,unit=fact", files)
    assert sorted(unit.name for unit in model.units) == ["(link a hub)", "(link b hub)", "(p a)", "(p b)"]
    by_name = {unit.name: {task.operators[i].name for i in unit.operators} for unit in model.units}
    assert by_name["(p a)"] == by_name["(link a hub)"] == {"(go a)"}
    for surface, message in [("(ready *)", "derived predicate"), ("(done *)", "action go changes done"),
                             ("(q *)", "admits no removal unit")]:
        with pytest.raises(SpecError, match=message):
            model_of(task, f"k=1,method=exact,unit=fact,surface={surface}", files)


def test_list_deletes_the_narrowest_fact(roads):
    """(drive t1 a b) needs (connected a b) and (truck t1), both of cost 1: the road goes, not the truck."""
    report, attacked = run_exact(roads, "k=1,method=list,ops=(drive t1 a b),unit=fact", ROADS)
    assert [unit["facts"] for unit in report["units"]] == [["(connected a b)"]]
    assert len(attacked.operators) == len(roads.operators) - 1


def test_a_stackelberg_task_refuses_fact_units(tmp_path):
    (tmp_path / "d.pddl").write_text("""(define (domain s) (:predicates (road) (open) (done))
      (:action fix_close :parameters () :precondition () :effect (not (open)))
      (:action attack_go :parameters () :precondition (and (road) (open)) :effect (done)))""")
    (tmp_path / "p.pddl").write_text("(define (problem s1) (:domain s) (:init (road) (open)) (:goal (done)))")
    files = (tmp_path / "d.pddl", tmp_path / "p.pddl")
    with pytest.raises(SpecError, match="unit=fact does not apply to a Stackelberg task"):
        model_of(translate(*files), "k=1,method=exact,unit=fact", files)


FACT_CASES = [
    ("every fact, k=1", "k=1,method=exact,unit=fact"),
    ("every fact, k=2", "k=2,method=exact,unit=fact"),
    ("roads only, k=2", "k=2,method=exact,unit=fact,surface=(connected * *)"),
    ("keep=solvable, k=2", "k=2,method=exact,unit=fact,keep=solvable"),
]


@pytest.mark.parametrize("name,spec", FACT_CASES, ids=[c[0] for c in FACT_CASES])
def test_exact_fact_units_match_enumeration(roads, name, spec):
    _, model = model_of(roads, spec, ROADS)
    best, _ = enumerate_best(roads, model)
    report, _ = run_exact(roads, spec, ROADS)
    assert report["unit"] == "fact" and report["proved"] is True
    assert (report["optimum"] if report["optimum"] is not None else math.inf) == best, report["units"]
    assert report["budget_used"] <= model.budget
    assert all(unit["facts"] == [unit["name"]] for unit in report["units"])
    if model.keep_solvable:
        assert report["unsolvable"] is False and report["witness_cost"] >= report["optimum"]


@pytest.mark.parametrize("threat", ["unit=fact,units-file=ROADS", "units-file=MIXED", "unit=fact,units-file=ROADS,keep=solvable"])
def test_exact_fact_units_with_costs_match_enumeration(roads, threat):
    threat = threat.replace("ROADS", str(ROAD_UNITS)).replace("MIXED", str(MIXED_UNITS))
    for budget in range(0, 7):
        spec = f"k={budget},method=exact,{threat}"
        _, model = model_of(roads, spec, ROADS)
        best, _ = enumerate_best(roads, model)
        report, _ = run_exact(roads, spec, ROADS)
        assert (report["optimum"] if report["optimum"] is not None else math.inf) == best, (budget, report["units"])
        assert report["budget_used"] == sum(unit["cost"] for unit in report["units"]) <= budget
        assert report["unit"] == ("fact" if "unit=fact" in threat else "named")
    names = [op.name for op in roads.operators]
    _, model = model_of(roads, f"k=1,method=exact,units-file={MIXED_UNITS}", ROADS)
    assert {names[i] for i in model.units[0].operators} == {"(drive t1 d e)", "(drive t1 b e)"}


_ENUMERATED: dict[tuple[str, int], dict] = {}
FACT_THREATS = ["unit=fact", "unit=fact,surface=(connected * *)", "unit=fact,keep=solvable", "unit=fact,units-file=ROADS",
                "units-file=ROADS,keep=solvable"]


@pytest.mark.parametrize("method", ["random", "random-plan", "bruteforce", "landmark", "window", "min-unsolvable"])
@pytest.mark.parametrize("threat", FACT_THREATS)
def test_other_methods_keep_the_contract_with_fact_units(roads, method, threat):
    if method in ("landmark", "min-unsolvable") and "keep" in threat:
        return  # they look for unsolvability: keep=solvable is refused
    threat = threat.replace("ROADS", str(ROAD_UNITS))
    for k in (1, 2, 5):
        spec = f"k={k},method={method},{threat}"
        report = assert_contract(roads, spec, _ENUMERATED.setdefault((threat, k), {}), ROADS)
        _, model = model_of(roads, spec, ROADS)
        facts = {unit.name: list(unit.facts) for unit in model.units}
        assert all(unit["facts"] == facts[unit["name"]] for unit in report["units"]), spec


def fact_run(fast_downward, spec: str):
    return fast_downward("--adversary", spec, *ROADS, "--search", "astar(lmcut())")


def test_fact_units_through_the_driver(fast_downward):
    run = fact_run(fast_downward, "k=2,method=exact,unit=fact,keep=solvable,surface=(connected * *)")
    assert run.returncode == 0, run.stderr
    report = run.report()
    assert report["unit"] == "fact" and len(report["units"]) == 2
    assert run.cost() == report["optimum"] > report["base_cost"]
    for position, unit in enumerate(report["units"], 1):
        assert f"Adversary removed fact {position}: {unit['facts'][0]}" in run.stdout


def test_bad_fact_input_is_one_line_and_36(fast_downward, tmp_path):
    (tmp_path / "fluent.json").write_text(json.dumps({"units": [{"name": "x", "facts": ["(at t1 a)"]}]}))
    (tmp_path / "unknown.json").write_text(json.dumps({"units": [{"name": "x", "facts": ["(connected a z)"]}]}))
    (tmp_path / "ops.json").write_text(json.dumps({"units": [{"name": "x", "operators": ["(drive * * *)"]}]}))
    for spec, message in [("k=1,unit=fact,surface=(road * *)", "no predicate of the domain"),
                          ("k=1,unit=fact,surface=(connected a e)", "matches no static fact"),
                          ("k=1,unit=fact,surface=(at * *)", "not a static fact"),
                          ("k=1,unit=maybe", "bad value for unit"),
                          ("k=1,units-file=fluent.json", "action drive changes at"),
                          ("k=1,units-file=unknown.json", "matches no static fact"),
                          ("k=1,unit=fact,units-file=ops.json", "lists facts only")]:
        run = fact_run(fast_downward, spec)
        lines = [line for line in run.stderr.splitlines() if line.strip()]
        assert run.returncode == 36 and len(lines) == 1 and message in lines[0], (spec, run.stderr)
        assert "Traceback" not in run.stdout + run.stderr


def test_robustness_curve_over_fact_units(tmp_path):
    """Closing the roads out of a one by one: 3 (a-b-e), 4 (a-c-e), 5 (a-d-e), then no way."""
    done = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), *map(str, ROADS), "--unit", "fact",
                           "--surface", "(connected * *)", "--out", str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    points = json.loads((tmp_path / "frontier.json").read_text())["frontier"]
    assert [(p["budget"], p["optimum"]) for p in points] == [(0, 3), (1, 4), (2, 5), (3, None)]
    assert points[-1]["removed"] == ["(connected a b)", "(connected a c)", "(connected a d)"]


@pytest.mark.parametrize("method", ["bruteforce", "random-plan"])
def test_a_budget_no_unit_fits_asks_no_planner(roads, method):
    """Every road costs at least 1 here: with k=0 nothing can go, so the method plans nothing (transport's
    roads cost their length, and bruteforce spent 16 s planning for k=3 where no road was affordable)."""
    from adversarial_translate.adversary.attack import attack, parse
    from adversarial_translate.adversary.core.budget import Budget
    from conftest import check_report

    spec = parse(f"k=0,method={method},units-file={ROAD_UNITS}")
    report = check_report(attack(copy.deepcopy(roads), spec, Budget(None), log=lambda line: None, pddl=ROADS))
    assert report["removed"] == [] and report.get("planner_calls", 0) == 0
    assert any("no unit fits the budget 0" in note for note in report["notes"])
