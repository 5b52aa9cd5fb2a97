"""Exact, landmark and min-unsolvable against exhaustive enumeration of every removal set."""

from __future__ import annotations

import copy
import itertools
import json
import math
import subprocess
import sys
import time

import pytest

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.relaxed.hitting_sets import find_hitting_set, minimum_hitting_set
from adversarial_translate.adversary.core.method import AttackContext
from adversarial_translate.adversary.methods.exact import ExactMethod
from adversarial_translate.adversary.methods.landmark import LandmarkMethod
from adversarial_translate.adversary.methods.min_unsolvable import MinUnsolvableMethod
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.attack import parse
from adversarial_translate.adversary.core.attack_report import build_report
from conftest import AIR_CARGO, DOMAIN, REPO, benchmarks_root, check_report, translate


def exhaustive(task, k: int) -> tuple[float, int | None]:
    """Best optimal cost (inf = unsolvable) over all sets of <= k operators, and the fewest to unsolvability."""
    oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=2)
    best, fewest = -math.inf, None
    for size in range(k + 1):
        sets = [frozenset(c) for c in itertools.combinations(range(len(task.operators)), size)]
        for result in oracle.solve_many(sets):
            cost = math.inf if result.unsolvable else result.cost
            best = max(best, cost)
            if result.unsolvable and fewest is None:
                fewest = size
    oracle.close()
    return best, fewest


def run_method(method, task, k: int, spec_text: str | None = None):
    """Run a method in process; the report it would produce is checked against the schema too."""
    spec = parse(spec_text or f"k={k},method={method.name}")
    result = method.attack(AttackContext(copy.copy(task), spec, Budget(None)))
    before = len(task.operators)
    check_report(build_report(spec, result, before, before - len(result.removals), 0.0))
    return result


def independent_hmax(task, removed) -> float:
    """h^max of the initial state by plain Bellman-Ford style iteration (not the code under test)."""
    value = {(var, val): 0.0 for var, val in enumerate(task.init.values)}
    changed = True
    while changed:
        changed = False
        for index, op in enumerate(task.operators):
            if index in removed:
                continue
            pre = list(op.prevail) + [(v, p) for v, p, _, _ in op.pre_post if p != -1]
            if any(f not in value for f in pre):
                continue
            cost = max([value[f] for f in pre], default=0.0) + op.cost
            for v, _, post, _ in op.pre_post:
                if value.get((v, post), math.inf) > cost:
                    value[(v, post)] = cost
                    changed = True
    return max(value.get(f, math.inf) for f in task.goal.pairs)


def small_tasks():
    tasks = [("air-cargo p02", DOMAIN, AIR_CARGO / "p02.pddl", 2),
             ("air-cargo detours", DOMAIN, REPO / "misc" / "tests" / "tasks" / "air-cargo-detours.pddl", 2),
             ("air-cargo one plane", DOMAIN, AIR_CARGO / "p03-one-plane.pddl", 1)]
    root = benchmarks_root()
    if root is not None:
        tasks.append(("miconic s1-0", root / "miconic" / "domain.pddl", root / "miconic" / "s1-0.pddl", 3))
        tasks.append(("gripper prob01", root / "gripper" / "domain.pddl", root / "gripper" / "prob01.pddl", 1))
    return tasks


@pytest.mark.parametrize("name, domain, problem, k", small_tasks(), ids=[t[0] for t in small_tasks()])
def test_exact_and_min_unsolvable_match_exhaustive_enumeration(name, domain, problem, k):
    task = translate(domain, problem)
    for budget in range(k + 1):
        best, _ = exhaustive(task, budget)
        result = run_method(ExactMethod(), task, budget)
        assert result.extra["proved"]
        got = math.inf if result.extra["unsolvable"] else result.extra["optimum"]
        assert got == best, (name, budget)
        assert len(result.removals) <= budget
    _, fewest = exhaustive(task, k)
    result = run_method(MinUnsolvableMethod(), task, k)
    assert result.extra["proved"]
    assert result.extra["min_removals"] == fewest
    if fewest is not None:
        assert len(result.indices) == fewest
        oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None))
        assert oracle.solve(frozenset(result.indices)).unsolvable
        oracle.close()


@pytest.mark.parametrize("name, domain, problem, k", small_tasks(), ids=[t[0] for t in small_tasks()])
def test_landmark_certificate_is_rechecked_by_independent_hmax(name, domain, problem, k):
    task = translate(domain, problem)
    result = run_method(LandmarkMethod(), task, k + 1)
    if result.removals:
        assert result.extra["certificate"]["hmax_infinite"]
        assert independent_hmax(task, set(result.indices)) == math.inf
        # No operator of it is redundant: without any one of them the relaxed goal is reachable.
        for index in result.indices:
            assert independent_hmax(task, set(result.indices) - {index}) < math.inf
    else:
        assert result.extra["certificate"] is None


def test_exact_answers_from_a_relaxed_landmark_without_searching(translated):
    task = translated("p02.pddl")
    result = run_method(ExactMethod(), task, 2)
    assert result.extra["proved"] and result.extra["unsolvable"]
    assert result.extra["evidence"]["planner_calls"] == 0
    assert result.extra["evidence"]["checks"][-1]["by"] == "relaxed landmark"
    assert independent_hmax(task, set(result.indices)) == math.inf
    # One removal fewer: no relaxed landmark, so the planner loop answers (finite optimum).
    result = run_method(ExactMethod(), task, 1)
    assert not result.extra["unsolvable"] and result.extra["evidence"]["planner_calls"] >= 1


def test_landmark_without_a_small_landmark_fills_the_budget(translated):
    task = translated("p02.pddl")
    result = run_method(LandmarkMethod(), task, 1, "k=1,method=landmark,fill=random-plan")
    assert len(result.removals) == 1 and result.removals[0].reason.startswith("fill (random-plan)")
    assert any("no disjunctive action landmark of size <= 1" in note for note in result.notes)


def test_hitting_sets():
    sets = [{1, 2}, {2, 3}, {3, 4}]
    assert minimum_hitting_set(sets, 3) in ({2, 3}, {2, 4}, {1, 3})
    assert find_hitting_set(sets, 1) is None
    assert find_hitting_set([], 0) == frozenset()


def test_exact_through_the_driver_reports_the_contract(fast_downward):
    run = fast_downward("--adversary", "k=1,method=exact", DOMAIN, AIR_CARGO / "p06.pddl",
                        "--search", "astar(lmcut())")
    report = run.report()
    assert run.returncode == 0 and run.cost() == 18
    assert report["optimum"] == 18 and report["proved"] is True and report["unsolvable"] is False
    assert report["evidence"]["planner_calls"] >= 2


def test_exact_refuses_a_non_optimal_planner(fast_downward):
    run = fast_downward("--adversary", "k=1,method=exact,planner=lama-first", DOMAIN, AIR_CARGO / "p02.pddl",
                        "--search", "astar(lmcut())")
    assert run.returncode == 36 and "not an optimal search" in run.stderr


def test_conditional_effects_are_refused(fast_downward, tmp_path):
    (tmp_path / "d.pddl").write_text("""(define (domain cond) (:requirements :strips :conditional-effects)
      (:predicates (a) (b) (c))
      (:action go :parameters () :precondition (a) :effect (and (b) (when (b) (c)))))""")
    (tmp_path / "p.pddl").write_text("(define (problem p) (:domain cond) (:init (a)) (:goal (c)))")
    run = fast_downward("--adversary", "k=1,method=landmark", tmp_path / "d.pddl", tmp_path / "p.pddl",
                        "--search", "astar(blind())")
    assert run.returncode == 34 and "conditional effects" in run.stderr
    assert "Traceback" not in run.stderr


def test_robustness_curve_command(tmp_path):
    done = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(DOMAIN),
                           str(AIR_CARGO / "p02.pddl"), "--max-k", "2", "--out", str(tmp_path), "--plot"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "| 1 | 6 | +0 |" in done.stdout and "| 2 | unsolvable |" in done.stdout
    assert "Fewest removals to unsolvability: 2" in done.stdout
    assert (tmp_path / "curve.png").stat().st_size > 1000
    unplotted = tmp_path / "no-plot"
    plain = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(DOMAIN), str(AIR_CARGO / "p02.pddl"),
                            "--max-k", "1", "--out", str(unplotted)], capture_output=True, text=True)
    assert plain.returncode == 0 and (unplotted / "curve.json").is_file() and not (unplotted / "curve.png").exists()
    lost = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(DOMAIN), str(AIR_CARGO / "p02.pddl"),
                           "--plot"], capture_output=True, text=True)
    assert lost.returncode == 36 and "--plot needs --out" in lost.stderr
    bad = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(DOMAIN),
                          str(AIR_CARGO / "p02.pddl"), "--max-k", "-1"], capture_output=True, text=True)
    assert bad.returncode == 36 and "Traceback" not in bad.stderr


def test_robustness_curve_creates_its_output_directory_and_files_are_0644(tmp_path):
    out = tmp_path / "new" / "curve"
    done = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(DOMAIN),
                           str(AIR_CARGO / "p02.pddl"), "--max-k", "1", "--out", str(out), "--plot"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    for name in ("curve.json", "curve.csv", "curve.md", "curve.png"):
        mode = (out / name).stat().st_mode & 0o777
        assert mode == 0o666 & ~_umask(), (name, oct(mode))
    bad = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(DOMAIN),
                          str(AIR_CARGO / "p02.pddl"), "--bogus"], capture_output=True, text=True)
    assert bad.returncode == 36 and len(bad.stderr.strip().splitlines()) == 1


def _umask() -> int:
    import os
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_robustness_curve_time_limit_counts_translation(tmp_path, monkeypatch):
    """--time-limit is the whole run's, as FD's --overall-time-limit: a translation that takes longer leaves
    no time for the frontier, which is written as open (timeout), not searched for a second limit."""
    from adversarial_translate.commands import robustness_curve

    original = robustness_curve.translate

    def slow_translate(*args):
        time.sleep(0.6)
        return original(*args)

    monkeypatch.setattr(robustness_curve, "translate", slow_translate)
    robustness_curve.main([str(DOMAIN), str(AIR_CARGO / "p02.pddl"), "--max-k", "1", "--time-limit", "0.5",
                           "--out", str(tmp_path)])
    written = json.loads((tmp_path / "frontier.json").read_text())
    assert not written["complete"] and written["open_because"] == "timeout"
    assert json.loads((tmp_path / "curve.json").read_text())["base_cost"] is None  # not even k = 0 was searched


def test_robustness_curve_plots_a_budget_left_open(tmp_path):
    """A budget the time limit left unanswered (optimal_cost None, not unsolvable) is a "?" bar, not a crash."""
    from adversarial_translate.commands import robustness_curve

    rows = [{"k": 0, "optimal_cost": 5.0, "unsolvable": False}, {"k": 1, "optimal_cost": None, "unsolvable": False}]
    robustness_curve.plot({"rows": rows}, tmp_path / "curve.png", "open")
    robustness_curve.plot({"rows": rows[1:]}, tmp_path / "only-open.png", "open")
    assert (tmp_path / "curve.png").stat().st_size > 1000 and (tmp_path / "only-open.png").stat().st_size > 1000


@pytest.mark.parametrize("cores", [1, 3])
def test_exact_asks_one_question_per_core_and_still_matches_enumeration(cores, monkeypatch):
    """With several cores the hitting-set loop searches several candidates at once: the same optima."""
    from adversarial_translate.adversary.oracle import fd_search

    task = translate(DOMAIN, REPO / "misc" / "tests" / "tasks" / "air-cargo-detours.pddl")
    expected = [exhaustive(task, budget)[0] for budget in range(3)]
    monkeypatch.setattr(fd_search, "available_cores", lambda: cores)
    solve, in_flight, most = fd_search.Oracle.solve, [0], [0]

    def counting(self, *args, **kwargs):
        in_flight[0] += 1
        most[0] = max(most[0], in_flight[0])
        try:
            return solve(self, *args, **kwargs)
        finally:
            in_flight[0] -= 1

    monkeypatch.setattr(fd_search.Oracle, "solve", counting)
    for budget, best in enumerate(expected):
        # One planner: planner=auto's race would run three at once on any number of cores.
        result = run_method(ExactMethod(), task, budget, f"k={budget},method=exact,planner=astar(lmcut())")
        assert result.extra["proved"]
        assert (math.inf if result.extra["unsolvable"] else result.extra["optimum"]) == best, budget
    assert most[0] == 1 if cores == 1 else 2 <= most[0] <= cores  # several at once, never more than the cores


def test_a_frontier_left_open_by_memory_says_so(tmp_path, monkeypatch, capsys):
    """A question that runs out of memory leaves the frontier open, and the table and frontier.json name
    memory, not time (here lmcut's memory is made to fail once a removal set is asked about)."""
    from adversarial_translate.adversary.oracle.fd_search import MEMORY, Oracle, PlanResult
    from adversarial_translate.commands import robustness_curve
    run = Oracle._run

    def fills_memory(self, removed, bound, limit, planner, *rest):
        if removed:
            return PlanResult(MEMORY, planner=planner.name, message="exit code 22")
        return run(self, removed, bound, limit, planner, *rest)

    monkeypatch.setattr(Oracle, "_run", fills_memory)
    robustness_curve.main([str(DOMAIN), str(AIR_CARGO / "p02.pddl"), "--max-k", "2", "--planner", "astar(lmcut())",
                           "--out", str(tmp_path)])
    printed = capsys.readouterr().out
    assert "(incomplete: memory ran out)" in printed and "time ran out" not in printed
    written = json.loads((tmp_path / "frontier.json").read_text())
    assert written["complete"] is False and written["open_because"] == "out-of-memory"
    assert written["frontier"][0]["budget"] == 0 and written["frontier"][0]["optimum"] is not None
