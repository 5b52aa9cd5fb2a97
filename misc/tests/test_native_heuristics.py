"""The C++ relaxed exploration (src/search/) against the Python one: the same h_add and h_ff values
(h_ff too: both use the same best-supporter tie-breaking) on many states of real tasks, with and
without removed operators; the build is in use; the fallback to Python."""

from __future__ import annotations

import math
import os
import random
from pathlib import Path

import pytest

from adversarial_translate.adversary.windows import native_heuristics
from adversarial_translate.adversary.windows.search_heuristics import RelaxedExploration, is_native, make_heuristic
from adversarial_translate.adversary.windows.task_search import Search
from adversarial_translate.adversary.windows.task_view import TaskView
from conftest import AIR_CARGO, DOMAIN, benchmarks_root, translate

FORCED_PYTHON = os.environ.get("ADVERSARY_NATIVE", "").lower() in ("0", "off")
needs_native = pytest.mark.skipif(FORCED_PYTHON, reason="ADVERSARY_NATIVE=0 forces Python")

# (benchmark folder, problem, domain file) of small IPC tasks, the paper domains' among them
IPC_TASKS = [("gripper", "prob01.pddl", "domain.pddl"), ("blocks", "probBLOCKS-4-0.pddl", "domain.pddl"),
             ("miconic", "s2-0.pddl", "domain.pddl"), ("logistics00", "probLOGISTICS-4-0.pddl", "domain.pddl"),
             ("airport", "p03-airport1-p2.pddl", "p03-domain.pddl"),
             ("floortile-opt14-strips", "p01-4-3-2.pddl", "domain.pddl"),
             ("barman-opt14-strips", "p435-1.pddl", "domain.pddl"),
             ("hiking-opt14-strips", "ptesting-1-2-3.pddl", "domain.pddl"),
             ("openstacks-opt14-strips", "p20_1.pddl", "domain_p20_1.pddl"),
             ("tetris-opt14-strips", "p01-6.pddl", "domain.pddl"),
             ("data-network-opt18-strips", "p12.pddl", "domain.pddl")]

# conditional effects and a derived predicate: several relaxed actions per operator, axioms
BRIEFCASE_DOMAIN = """(define (domain briefcase) (:requirements :adl :derived-predicates)
 (:types place thing)
 (:constants home - place)
 (:predicates (at-case ?p - place) (at ?t - thing ?p - place) (in ?t - thing) (road ?a ?b - place)
              (case-home))
 (:derived (case-home) (at-case home))
 (:action move :parameters (?a ?b - place) :precondition (and (at-case ?a) (road ?a ?b))
  :effect (and (not (at-case ?a)) (at-case ?b)
               (forall (?t - thing) (when (in ?t) (and (at ?t ?b) (not (at ?t ?a)))))))
 (:action put-in :parameters (?t - thing ?p - place) :precondition (and (at ?t ?p) (at-case ?p))
  :effect (in ?t))
 (:action take-out :parameters (?t - thing) :precondition (in ?t) :effect (not (in ?t))))"""
BRIEFCASE_PROBLEM = """(define (problem bc) (:domain briefcase)
 (:objects a b c - place d1 d2 d3 - thing)
 (:init (at-case home) (at d1 a) (at d2 b) (at d3 home) (road home a) (road a b) (road b c)
        (road c home) (road a home) (road b home))
 (:goal (and (at d1 c) (at d2 home) (at d3 b) (case-home))))"""


def sample_states(view: TaskView, count: int, seed: int) -> list[tuple[int, ...]]:
    """The initial state and the states of seeded random walks (restarting every 30 steps)."""
    rng = random.Random(seed)
    states, state = [view.init], view.init
    for step in range(1, 10 * count):
        ops = list(view.applicable(state))
        state = view.init if not ops or step % 30 == 0 else view.successor(state, rng.choice(ops))
        states.append(state)
        if len(states) == count:
            break
    return states


def assert_agree(view: TaskView, states: list[tuple[int, ...]]) -> int:
    """C++ == Python for h_add and h_ff on every state; how many states are relaxed dead ends."""
    exploration = RelaxedExploration(view, native=True)
    dead = 0
    for state in states:
        h_add, h_ff = exploration.h_add(state), exploration.h_ff(state)
        assert h_add == exploration.python_h_add(state), state
        assert h_ff == exploration.python_h_ff(state), state
        assert h_ff <= h_add
        dead += h_add == math.inf
    return dead


def check_task(task, seed: int = 0, states: int = 150) -> None:
    view = TaskView(task)
    sampled = sample_states(view, states, seed)
    assert assert_agree(view, sampled) < len(sampled)  # some dead ends (airport has them)
    rng = random.Random(seed)
    for fraction in (0.05, 0.3):  # removals: some states become relaxed dead ends
        view.alive = [True] * len(view.operators)
        for op in rng.sample(range(len(view.operators)), max(1, int(fraction * len(view.operators)))):
            view.remove(op)
        assert_agree(view, sampled)


@needs_native
def test_the_library_is_built_and_used():
    assert native_heuristics.load() is not None, native_heuristics.load_error()
    view = TaskView(translate(DOMAIN, AIR_CARGO / "p02.pddl"))
    assert is_native(make_heuristic("add", view)) and is_native(make_heuristic("ff", view))
    assert is_native(make_heuristic("goalcount", view)) is None


@needs_native
@pytest.mark.parametrize("problem", ["p02.pddl", "p04.pddl", "p06.pddl"])
def test_air_cargo(problem):
    check_task(translate(DOMAIN, AIR_CARGO / problem), states=250)


@needs_native
@pytest.mark.parametrize("folder,problem,domain", IPC_TASKS)
def test_small_ipc_tasks(folder, problem, domain):
    root = benchmarks_root()
    if root is None or not (root / folder / problem).is_file():
        pytest.skip("IPC benchmarks not found")
    check_task(translate(root / folder / domain, root / folder / problem))


@needs_native
def test_conditional_effects_and_axioms(tmp_path: Path):
    (tmp_path / "domain.pddl").write_text(BRIEFCASE_DOMAIN)
    (tmp_path / "problem.pddl").write_text(BRIEFCASE_PROBLEM)
    task = translate(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    assert any(cond for op in task.operators for *_, cond in op.pre_post) and task.axioms
    check_task(task, states=200)


@needs_native
def test_removals_during_search_are_honored():
    """Removing operators mid-search (as the window attack does) changes the C++ values at once."""
    view = TaskView(translate(DOMAIN, AIR_CARGO / "p02.pddl"))
    exploration = RelaxedExploration(view, native=True)
    before = exploration.h_add(view.init)
    loads_of_c1 = [i for i, name in enumerate(view.names) if name.startswith("(load c1")]
    for op in loads_of_c1:
        view.remove(op)
    assert exploration.h_add(view.init) == exploration.h_ff(view.init) == math.inf != before
    view.alive = [True] * len(view.operators)
    assert exploration.h_add(view.init) == before


@needs_native
@pytest.mark.parametrize("algorithm,heuristic", [("astar", "add"), ("gbfs", "ff")])
def test_searches_expand_the_same_nodes(algorithm, heuristic):
    """Same values, same tie-breaking: the C++ and Python heuristics drive identical searches."""
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    outcomes = []
    for native in (True, False):
        view = TaskView(task)
        exploration = RelaxedExploration(view, native=native)
        h = exploration.h_add if heuristic == "add" else exploration.h_ff
        search = Search(view, algorithm, h, max_expansions=300)
        outcome = search.run()
        outcomes.append((outcome.status, outcome.plan, outcome.expansions, outcome.generated, search.states))
    assert outcomes[0] == outcomes[1]


def test_missing_library_falls_back_to_python_with_one_note(monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("ADVERSARY_NATIVE", str(tmp_path / "libmissing.so"))
    monkeypatch.setattr(native_heuristics, "_loaded", False)
    monkeypatch.setattr(native_heuristics, "_library", None)
    monkeypatch.setattr(native_heuristics, "_load_error", None)
    view = TaskView(translate(DOMAIN, AIR_CARGO / "p02.pddl"))
    first, second = make_heuristic("add", view), make_heuristic("ff", view)
    assert is_native(first) is False and is_native(second) is False
    assert 0 < second(view.init) <= first(view.init) < math.inf
    assert capsys.readouterr().err.count("unavailable") == 1
    with pytest.raises(RuntimeError, match="unavailable"):
        RelaxedExploration(view, native=True)
