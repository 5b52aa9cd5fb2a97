"""Threat models (surfaces, units with costs, keep=solvable, Stackelberg tasks) against exhaustive enumeration.

For every set of units within the budget the attacked task is searched optimally; the exact method
must find the best of them (with keep=solvable, the best finite one), and the frontier must list
exactly the budgets where that best rises.
"""

from __future__ import annotations

import copy
import itertools
import json
import math
import subprocess
import sys

import pytest

from adversarial_translate.adversary import threat_model
from adversarial_translate.adversary.attack import attack, parse
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.relaxed.frontier import frontier
from adversarial_translate.adversary.relaxed.interdiction import InterdictionSolver
from adversarial_translate.errors import SpecError, UnsupportedTask
from conftest import AIR_CARGO, DOMAIN, REPO, benchmarks_root, check_report, translate

DETOURS = REPO / "misc" / "tests" / "tasks" / "air-cargo-detours.pddl"


def enumerate_best(task, model) -> tuple[float, dict[int, float]]:
    """Best optimal cost (inf: unsolvable) over unit sets within the budget, and per total cost spent."""
    oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=2)
    by_cost: dict[int, float] = {}
    sets = [frozenset(c) for size in range(len(model.units) + 1)
            for c in itertools.combinations(range(len(model.units)), size) if model.cost_of(c) <= model.budget]
    for units, result in zip(sets, oracle.solve_many([model.operators_of(s) for s in sets])):
        cost = math.inf if result.unsolvable else result.cost
        if model.keep_solvable and math.isinf(cost):
            continue
        spent = model.cost_of(units)
        by_cost[spent] = max(by_cost.get(spent, -math.inf), cost)
    oracle.close()
    return max(by_cost.values()), by_cost


def run_exact(task, spec_text: str, pddl=None) -> tuple[dict, object]:
    """Attack a copy of `task` in process (`pddl`: the domain and problem files, for fact units)."""
    attacked = copy.deepcopy(task)
    report = check_report(attack(attacked, parse(spec_text), Budget(None), log=lambda line: None, pddl=pddl))
    return report, attacked


def model_of(task, spec_text: str, pddl=None):
    task = copy.deepcopy(task)
    return task, threat_model.build(task, parse(spec_text), pddl)


@pytest.fixture(scope="module")
def units_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("units") / "units.json"
    path.write_text(json.dumps({"units": [
        {"name": "close jfk", "operators": ["(fly * * jfk)", "(fly * jfk *)"], "cost": 3},
        {"name": "close sfo-phx", "operators": ["(fly * sfo phx)", "(fly * phx sfo)"], "cost": 1},
        {"name": "close phx-jfk", "operators": ["(fly * phx jfk)"], "cost": 1},
        {"name": "no unloading of c1", "operators": ["(unload c1 * *)"], "cost": 2},
    ]}))
    return path


CASES = [
    ("surface fly, k=1", DETOURS, "k=1,method=exact,surface=(fly * * *)"),
    ("surface fly, k=2", DETOURS, "k=2,method=exact,surface=(fly * * *)"),
    ("surface loads at jfk, k=2", AIR_CARGO / "p02.pddl", "k=2,method=exact,surface=(load * * jfk)(fly * sfo *)"),
    ("keep=solvable, k=2", AIR_CARGO / "p02.pddl", "k=2,method=exact,keep=solvable"),
    ("keep=solvable, surface, k=3", DETOURS, "k=3,method=exact,keep=solvable,surface=(fly * * *)"),
]


@pytest.mark.parametrize("name,problem,spec", CASES, ids=[c[0] for c in CASES])
def test_exact_with_a_threat_model_matches_enumeration(name, problem, spec):
    task = translate(DOMAIN, problem)
    _, model = model_of(task, spec)
    best, _ = enumerate_best(task, model)
    report, attacked = run_exact(task, spec)
    assert report["proved"] is True
    assert (report["optimum"] if report["optimum"] is not None else math.inf) == best, report["units"]
    assert report["budget_used"] <= model.budget
    assert all(op in [o.name for o in task.operators] for unit in report["units"] for op in unit["operators"])
    if model.keep_solvable:
        assert report["unsolvable"] is False and report["witness_cost"] >= report["optimum"]


def test_units_with_costs_match_enumeration(units_file):
    task = translate(DOMAIN, DETOURS)
    for budget in range(0, 6):
        spec = f"k={budget},method=exact,units-file={units_file}"
        _, model = model_of(task, spec)
        best, _ = enumerate_best(task, model)
        report, _ = run_exact(task, spec)
        assert (report["optimum"] if report["optimum"] is not None else math.inf) == best, (budget, report["units"])
        assert report["budget_used"] == sum(unit["cost"] for unit in report["units"]) <= budget


def stackelberg_tasks():
    root = benchmarks_root()
    if root is None:
        return []
    base = root / "stackelberg-aaai18"
    return [(family, problem) for family, problem in (("aaai18-no-mystery-robustness-rs42-tc2", "prob01.pddl"),
                                                      ("aaai18-no-mystery-robustness-rs42-tc4", "prob02.pddl"))
            if (base / family / problem).is_file()]


@pytest.mark.skipif(not stackelberg_tasks(), reason="the shared Stackelberg benchmarks are not here")
@pytest.mark.parametrize("family,problem", stackelberg_tasks())
def test_stackelberg_frontier_matches_enumeration(family, problem):
    folder = benchmarks_root() / "stackelberg-aaai18" / family
    full = translate(folder / "domain.pddl", folder / problem)
    task, model = model_of(full, "k=100,method=exact")
    assert model.kind == "stackelberg" and model.units
    _, by_cost = enumerate_best(task, model)
    oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=1)
    found = frontier(InterdictionSolver(oracle, model=model), model.budget)
    oracle.close()
    assert found.complete
    best_so_far, expected = -math.inf, []
    for spent in sorted(by_cost):  # the Pareto points: where the best so far rises
        if by_cost[spent] > best_so_far:
            best_so_far = by_cost[spent]
            expected.append((spent, None if math.isinf(best_so_far) else best_so_far))
            if math.isinf(best_so_far):
                break
    assert [(p["budget"], p["optimum"]) for p in found.points] == expected


def test_bad_threat_model_input_is_one_line(tmp_path):
    task = translate(DOMAIN, AIR_CARGO / "p02.pddl")
    (tmp_path / "bad.json").write_text("{not json")
    (tmp_path / "costly.json").write_text(json.dumps({"units": [{"name": "x", "operators": ["(fly * * *)"], "cost": 0}]}))
    for spec, message in [("k=1,method=exact,surface=(drive * *)", "no grounded operator has"),
                          ("k=1,method=exact,surface=(fly nobody * *)", "matches no grounded operator"),
                          ("k=1,method=exact,surface=fly", "cannot read surface patterns"),
                          (f"k=1,method=exact,units-file={tmp_path / 'bad.json'}", "cannot be used"),
                          (f"k=1,method=exact,units-file={tmp_path / 'costly.json'}", "cost must be"),
                          (f"k=1,method=exact,units-file={tmp_path / 'missing.json'}", "cannot be used"),
                          ("k=1,method=min-unsolvable,keep=solvable", "keep=solvable forbids"),
                          ("k=1,method=exact,format=stackelberg", "neither a leader")]:
        with pytest.raises(SpecError, match=message):
            attack(copy.deepcopy(task), parse(spec), Budget(None), log=lambda line: None)


def test_bad_threat_model_input_through_the_driver_is_one_line_and_fds_code(fast_downward, tmp_path):
    """As a user meets them: the driver's input error (36) or unsupported (34), one line, no traceback."""
    (tmp_path / "bad.json").write_text("{not json")
    (tmp_path / "d.pddl").write_text(ENABLING_LEADER)
    (tmp_path / "p.pddl").write_text("(define (problem s1) (:domain s) (:init) (:goal (done)))")
    cargo = [DOMAIN, AIR_CARGO / "p02.pddl"]
    for spec, task, code, message in [
            ("k=1,surface=(drive * *)", cargo, 36, "no grounded operator has"),
            (f"k=1,units-file={tmp_path / 'bad.json'}", cargo, 36, "cannot be used"),
            ("k=1,method=exact,format=stackelberg", cargo, 36, "neither a leader"),
            ("k=1,method=exact", [tmp_path / "d.pddl", tmp_path / "p.pddl"], 34, "leader action (fix_open )")]:
        run = fast_downward("--adversary", spec, *task, "--search", "astar(lmcut())")
        lines = [line for line in run.stderr.splitlines() if line.strip()]
        assert run.returncode == code and len(lines) == 1 and message in lines[0], (spec, run.stderr)
        assert "Traceback" not in run.stdout + run.stderr


ENABLING_LEADER = """(define (domain s) (:predicates (open) (done))
      (:action fix_open :parameters () :precondition () :effect (open))
      (:action attack_go :parameters () :precondition (open) :effect (done)))"""


def test_a_leader_action_that_enables_the_follower_is_unsupported(tmp_path):
    (tmp_path / "d.pddl").write_text(ENABLING_LEADER)
    (tmp_path / "p.pddl").write_text("(define (problem s1) (:domain s) (:init) (:goal (done)))")
    task = translate(tmp_path / "d.pddl", tmp_path / "p.pddl")
    with pytest.raises(UnsupportedTask, match="enables follower action"):
        attack(task, parse("k=1,method=exact"), Budget(None), log=lambda line: None)


_ENUMERATED: dict[tuple[str, int], dict] = {}  # (threat, k) -> {"best": best over all unit sets}, shared by methods
CONTRACT_SPECS = ["surface=(fly * * *)", "keep=solvable,surface=(fly * * *)", "UNITS"]


@pytest.mark.parametrize("method", ["random", "random-plan", "bruteforce", "landmark", "exact", "min-unsolvable", "window",
                                    "window-plan", "window-damage"])
@pytest.mark.parametrize("threat", CONTRACT_SPECS)
def test_every_method_keeps_the_contract(method, threat, units_file):
    threat = threat.replace("UNITS", f"units-file={units_file}")
    if method in ("landmark", "min-unsolvable") and "keep" in threat:
        return  # refused: test_bad_threat_model_input_is_one_line
    task = translate(DOMAIN, DETOURS)
    for k in (1, 2):
        spec = (f"k={k},method={method},{threat}".replace("method=window-plan", "method=window,select=plan,cut=none")
                .replace("method=window-damage", "method=window,select=damage,cut=none"))
        assert_contract(task, spec, _ENUMERATED.setdefault((threat, k), {}))


def assert_contract(task, spec: str, enumerated: dict, pddl=None) -> dict:
    """Run `spec`: removals within the surface and the budget, named units of the model, a plan left
    under keep=solvable, and a claim of unsolvability that enumeration confirms (`enumerated` caches
    the best over all unit sets, shared by the methods); returns the report."""
    _, model = model_of(task, spec, pddl)
    admitted = set(model.operators_of(range(len(model.units))))
    names = [op.name for op in task.operators]
    report, attacked = run_exact(task, spec, pddl)
    assert {names.index(name) for name in report["removed"]} <= admitted, spec
    assert report["budget_used"] <= model.budget and report["budget_used"] == sum(u["cost"] for u in report["units"])
    assert {unit["name"] for unit in report["units"]} <= {unit.name for unit in model.units}
    if model.keep_solvable:
        oracle = Oracle(attacked, from_text("astar(lmcut())"), Budget(None), jobs=1)
        assert oracle.solve().solved, spec  # still a plan, whatever the method did
        oracle.close()
        assert report["witness_cost"] is not None
    if report.get("attacked_unsolvable") is True:
        if "best" not in enumerated:
            enumerated["best"] = enumerate_best(task, model)[0]
        assert math.isinf(enumerated["best"]), spec  # claimed unsolvable: enumeration agrees that is reachable
    return report


def test_list_under_a_threat_model(units_file):
    task = translate(DOMAIN, DETOURS)
    report, _ = run_exact(task, f"k=3,method=list,ops=(fly p1 sfo jfk)(fly p1 phx jfk),units-file={units_file}")
    assert [unit["name"] for unit in report["units"]] == ["close jfk"] and report["budget_used"] == 3
    with pytest.raises(SpecError, match="outside the surface"):
        run_exact(task, "k=1,method=list,ops=(load c1 p1 sfo),surface=(fly * * *)")


def test_random_redraws_a_unit_the_planner_finds_no_plan_without(monkeypatch):
    """keep=solvable with the relaxed check out of the way: a drawn unit after which the witness planner
    finds no plan is passed over and another drawn, so the budget is spent (p02 keeps a plan after some
    pairs of fly removals, not after others) and the witness had nothing to undo."""
    from adversarial_translate.adversary.methods import unit_draw
    monkeypatch.setattr(unit_draw, "relaxed_check", lambda context: None)
    task = translate(DOMAIN, AIR_CARGO / "p02.pddl")
    redrawn = 0
    for seed in range(8):
        spec = f"k=2,method=random,keep=solvable,surface=(fly * * *),seed={seed}"
        report = assert_contract(task, spec, _ENUMERATED.setdefault(("p02 fly keep", 2), {}))
        assert report["budget_used"] == 2, spec
        assert not any("undid" in note for note in report.get("notes", [])), spec
        redrawn += any("passed over" in note for note in report.get("notes", []))
    assert redrawn  # some seed drew a unit that left no plan


def test_units_the_witness_search_undoes_are_not_reported(monkeypatch):
    """A unit the witness search takes back is neither removed nor in `units` and `budget_used`."""
    from adversarial_translate.adversary.methods import unit_draw
    monkeypatch.setattr(unit_draw, "stays_solvable", lambda *args: True)  # the draw checks nothing
    task = translate(DOMAIN, AIR_CARGO / "p02.pddl")
    undid = 0
    for seed in range(8):
        spec = f"k=2,method=random,keep=solvable,surface=(fly * * *),seed={seed}"
        report = assert_contract(task, spec, _ENUMERATED.setdefault(("p02 fly keep", 2), {}))
        assert sorted(name for unit in report["units"] for name in unit["operators"]) == sorted(report["removed"])
        undid += any("undid" in note for note in report.get("notes", []))
    assert undid  # some seed drew a pair that leaves no plan, which the witness search took back


def test_the_window_method_passes_over_a_unit_that_leaves_no_plan_though_the_relaxation_keeps_one():
    """p02 without both flights from JFK to SFO has no plan (c2 cannot get to SFO), but in the delete
    relaxation the planes stay where they were, so only the planner sees it: the window method's unit
    picker must ask it before taking the second, and reuse a plan it found for a harmless unit."""
    from adversarial_translate.adversary.core.method import AttackContext
    from adversarial_translate.adversary.methods.window_units import UnitPicker
    task, model = model_of(translate(DOMAIN, AIR_CARGO / "p02.pddl"), "k=2,method=window,keep=solvable,surface=(fly * * *)")
    names = [op.name for op in task.operators]
    plans: list = []
    picker = UnitPicker(AttackContext(task, parse("k=2,method=window,keep=solvable"), Budget(None), model=model), plans)
    first = picker.unit_for(names.index("(fly p2 jfk sfo)"))
    assert first is not None
    picker.take(first)
    assert plans  # the planner's plan without the first unit, kept as a witness
    assert picker.relaxed.goal_reachable(model.operators_of([first, *model.by_operator[names.index("(fly p1 jfk sfo)")]]))
    assert picker.unit_for(names.index("(fly p1 jfk sfo)")) is None
    known = len(plans)
    assert picker.unit_for(names.index("(fly p2 sfo jfk)")) is not None  # p2 never gets to SFO: harmless
    assert len(plans) == known  # a known plan avoids it: no planner call


@pytest.mark.parametrize("threat", ["surface=(fly * * *)", "UNITS"])
def test_min_unsolvable_under_a_threat_model_matches_enumeration(threat, units_file):
    """The cheapest unit set that leaves no plan, by enumeration: what min-unsolvable must find (or
    prove that none fits the budget)."""
    threat = threat.replace("UNITS", f"units-file={units_file}")
    task = translate(DOMAIN, DETOURS)
    for budget in (2, 3):
        spec = f"k={budget},method=min-unsolvable,{threat}"
        _, model = model_of(task, spec)
        _, by_cost = enumerate_best(task, model)
        cheapest = min((spent for spent, cost in by_cost.items() if math.isinf(cost)), default=None)
        report, _ = run_exact(task, spec)
        assert report["proved"], spec
        assert report["min_removals"] == cheapest, spec
        assert report["budget_used"] == (cheapest or 0), spec


@pytest.mark.skipif(not stackelberg_tasks(), reason="the shared Stackelberg benchmarks are not here")
@pytest.mark.parametrize("family,problem", stackelberg_tasks())
@pytest.mark.parametrize("keep", ["", ",keep=solvable"])
def test_every_method_keeps_the_contract_on_stackelberg_tasks(family, problem, keep):
    """The leader's actions as units with the metric's costs, every method, budgets up to the whole
    frontier: removals are leader units within the budget, a plan is left under keep=solvable, and
    a claim of unsolvability is one enumeration confirms."""
    folder = benchmarks_root() / "stackelberg-aaai18" / family
    task = translate(folder / "domain.pddl", folder / problem)
    methods = ["random", "random-plan", "bruteforce", "exact", "window", "window-damage"]
    if not keep:
        methods += ["landmark", "min-unsolvable"]
    for budget in (1, 4):
        for method in methods:
            spec = (f"k={budget},method={method}{keep}"
                    .replace("method=window-damage", "method=window,select=damage,cut=none"))
            report = assert_contract(task, spec, _ENUMERATED.setdefault((family + problem + keep, budget), {}))
            assert all(unit["name"].startswith("(fix_") for unit in report["units"]), spec


@pytest.mark.parametrize("threat", ["surface=(load * * *)(unload * * *)", "UNITS"])  # cheapest cuts: 3 and 2
@pytest.mark.parametrize("method", ["landmark", "window"])
def test_the_certified_cut_is_the_cheapest_relaxed_landmark_within_the_surface(method, threat, units_file):
    """By enumeration of every unit set within the budget: the cut costs what the cheapest set that cuts
    the goal off in the delete relaxation costs; where none fits, landmark removes nothing."""
    from adversarial_translate.adversary.relaxed.reachability import RelaxedTask
    threat = threat.replace("UNITS", f"units-file={units_file}")
    task = translate(DOMAIN, DETOURS)
    cut_at = []
    for budget in (1, 2, 3, 4):
        spec = f"k={budget},method={method},{threat}"
        _, model = model_of(task, spec)
        relaxed = RelaxedTask(task)
        cutting = [model.cost_of(c) for size in range(len(model.units) + 1)
                   for c in itertools.combinations(range(len(model.units)), size)
                   if model.cost_of(c) <= budget and not relaxed.goal_reachable(model.operators_of(c))]
        report, _ = run_exact(task, spec)
        if cutting:
            assert report["attacked_unsolvable"] is True and report["budget_used"] == min(cutting), spec
            cut_at.append(budget)
        elif method == "landmark":
            assert report["budget_used"] == 0 and report.get("attacked_unsolvable") is not True, spec
    assert cut_at and cut_at != [1, 2, 3, 4]  # some budgets afford a cut, some do not


def test_a_stackelberg_task_whose_leader_actions_the_translator_dropped_stays_one(tmp_path):
    """fix_block can never apply, so the translator drops it and only attack_go is left (as on nomystery-tc1
    prob08): still the follower's task with no unit to remove, so the frontier is the optimum alone, not
    the plain frontier that removes the follower's own action."""
    (tmp_path / "d.pddl").write_text("""(define (domain s) (:requirements :strips) (:predicates (never) (blocked) (done))
      (:action fix_block :parameters () :precondition (never) :effect (blocked))
      (:action attack_go :parameters () :precondition (not (blocked)) :effect (done)))""")
    (tmp_path / "p.pddl").write_text("(define (problem s1) (:domain s) (:init) (:goal (done)))")
    pddl = (tmp_path / "d.pddl", tmp_path / "p.pddl")
    task, model = model_of(translate(*pddl), "k=1,method=exact", pddl)
    assert model.kind == "stackelberg" and not model.units and [op.name for op in task.operators] == ["(attack_go )"]
    done = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), *map(str, pddl), "--out", str(tmp_path / "out")],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    frontier = json.loads((tmp_path / "out" / "frontier.json").read_text())
    assert [(p["budget"], p["optimum"]) for p in frontier["frontier"]] == [(0, 1)] and frontier["complete"]
