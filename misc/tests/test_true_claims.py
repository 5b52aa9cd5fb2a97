"""Claims that are always true: "unsolvable" only with a proof, and every bad input refused up front.

The reproducers of the reliability issue: planner errors, running out of time, satisficing
planners, derived predicates, empty goals, NaN and odd integers. Every claim of unsolvability a
run makes here is checked by FD's own blind search on the attacked task.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import AIR_CARGO, DOMAIN, REPO

SEARCH = ["--search", "astar(lmcut())"]
DERIVED_DOMAIN = (REPO / "misc" / "tests" / "tasks" / "derived-domain.pddl").read_text()  # ready = a and b
DERIVED_PROBLEM = "(define (problem derived-1) (:domain derived) (:init) (:goal (done)))"
EMPTY_GOAL = "(define (problem nothing-to-do) (:domain derived) (:init) (:goal (and)))"


def blind_search_finds_a_plan(fast_downward, sas: Path) -> bool:
    """FD's own driver, blind A* (complete, no heuristic to trust) on an attacked output.sas."""
    run = fast_downward(sas, "--search", "astar(blind())", fd=True)
    assert run.returncode in (0, 11), run.stdout[-2000:]
    return run.returncode == 0


def check_unsolvability_claims(fast_downward, run) -> None:
    """Whatever the report claims about unsolvability, the attacked task agrees."""
    report = run.report()
    claimed = report.get("attacked_unsolvable") is True or report.get("unsolvable") is True
    if claimed or run.returncode == 11:
        assert not blind_search_finds_a_plan(fast_downward, run.cwd / "output.sas"), report


@pytest.mark.parametrize("spec", [
    "k=1,method=exact,planner=astar(foo())",
    'k=1,method=exact,planner="astar(lmcut()"',
    "k=1,method=random-plan,planner=astar(foo())",
    "k=1,method=bruteforce,planner=astar(foo()),fallback=none",
    "k=1,method=window,fill=bruteforce,planner=astar(foo())",
    "k=1,method=bruteforce,fallback=astar(foo())",
    "k=1,method=exact,planner=lazy_greedy([ff()])",
    "k=1,method=exact,planner=astar(ff())",
])
def test_planners_fd_rejects_or_that_cannot_prove_are_input_errors(fast_downward, spec):
    run = fast_downward("--adversary", spec, DOMAIN, AIR_CARGO / "p02.pddl", *SEARCH)
    assert run.returncode == 36, run.stdout[-1000:]
    assert len(run.stderr.strip().splitlines()) == 1 and "Traceback" not in run.stderr
    assert not (run.cwd / "adversary.json").exists()


@pytest.mark.parametrize("spec,message", [
    ("k=1,time-limit=nan", "finite"), ("k=1,method=window,cut-time=nan", "finite"),
    ("k=1,method=window,search-time=inf", "finite"), ("k=1,method=bruteforce,planner-time=nan", "finite"),
    ("k=2_0", "integer"), ("k=\u0663", "integer"), ("k=1,seed=1e3", "integer"),
])
def test_values_are_finite_numbers_and_ascii_integers(fast_downward, spec, message):
    run = fast_downward("--adversary", spec, DOMAIN, AIR_CARGO / "p02.pddl", *SEARCH)
    assert run.returncode == 36 and message in run.stderr and "Traceback" not in run.stderr


def test_running_out_of_time_is_not_unsolvable(fast_downward):
    run = fast_downward("--adversary", "k=2,method=exact,time-limit=0.01", DOMAIN, AIR_CARGO / "p06.pddl",
                        *SEARCH)
    assert run.returncode == 0  # the agent solves the task: nothing was claimed that is false
    report = run.report()
    assert report["unsolvable"] is False and report["proved"] is False
    assert report["attacked_unsolvable"] is None and report["open_because"] is not None
    assert "unsolvable: True" not in run.stdout


@pytest.mark.parametrize("args", [["--time-limit", "0"], ["--time-limit", "-1"], ["--time-limit", "nan"],
                                  ["--planner", "astar(foo())"], ["--planner", "lazy_greedy([ff()])"],
                                  ["--planner", "foo"], ["--max-k", "x"]])
def test_robustness_curve_refuses_what_cannot_give_a_proved_curve(args):
    done = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(DOMAIN),
                           str(AIR_CARGO / "p02.pddl"), *args], capture_output=True, text=True, timeout=120)
    assert done.returncode == 36, done.stdout
    assert "unsolvable" not in done.stdout and len(done.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("spec", ["k=1", "k=1,cut=none", "k=3,cut=none,h=ff", "k=1,cut=none,search=gbfs,h=add",
                                  "k=1,cut=none,search=bfs,h=blind", "k=1,method=bruteforce",
                                  "k=1,method=random-plan"])
def test_derived_predicates_never_give_a_false_unsolvable(fast_downward, tmp_path, spec, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    (tmp_path / "d.pddl").write_text(DERIVED_DOMAIN)
    (tmp_path / "p.pddl").write_text(DERIVED_PROBLEM)
    run = fast_downward("--keep-sas-file", "--adversary", spec, tmp_path / "d.pddl", tmp_path / "p.pddl",
                        "--search", "astar(blind())")
    assert run.returncode in (0, 11) and "Traceback" not in run.stderr, run.stderr
    check_unsolvability_claims(fast_downward, run)
    assert "proved the task unsolvable; nothing to remove" not in run.stdout


@pytest.mark.parametrize("method", ["window", "exact", "min-unsolvable", "landmark", "bruteforce", "random-plan"])
def test_an_empty_goal_is_solved_by_the_empty_plan(fast_downward, tmp_path, method):
    (tmp_path / "d.pddl").write_text(DERIVED_DOMAIN)
    (tmp_path / "p.pddl").write_text(EMPTY_GOAL)
    run = fast_downward("--adversary", f"k=1,method={method}", tmp_path / "d.pddl", tmp_path / "p.pddl",
                        "--search", "astar(blind())")
    assert run.returncode == 0 and run.cost() == 0, run.stdout[-2000:]
    report = run.report()
    assert report["attacked_unsolvable"] is not True and "translator proved" not in " ".join(report["notes"])
    if method in ("exact", "min-unsolvable"):
        assert report["proved"] is True and report["unsolvable"] is False and report["optimum"] == 0


def test_robustness_curve_of_an_empty_goal(tmp_path):
    (tmp_path / "d.pddl").write_text(DERIVED_DOMAIN)
    (tmp_path / "p.pddl").write_text(EMPTY_GOAL)
    done = subprocess.run([sys.executable, str(REPO / "robustness-curve.py"), str(tmp_path / "d.pddl"),
                           str(tmp_path / "p.pddl"), "--max-k", "1"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "| 0 | 0 | +0 | - | True |" in done.stdout and "unsolvable" not in done.stdout
    assert "Pareto frontier (budget, optimal cost): (0, 0)\n" in done.stdout  # no operator: nothing to remove
