"""h^2 reachability (relaxed/h2.py, src/search/h2_reachability.cc): C++ and Python agree, every dead end
it reports is unsolvable by FD's exhaustive search, it agrees with FD's own hm(m=2) about the
initial state, and it proves what the delete relaxation cannot (nomystery with too little fuel)."""

from __future__ import annotations

import random

import pytest

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.relaxed.dead_ends import DeadEnds
from adversarial_translate.adversary.relaxed.h2 import H2Reachability
from adversarial_translate.adversary.relaxed.reachability import RelaxedTask
from conftest import AIR_CARGO, DOMAIN, REPO, benchmarks_root, translate

ROADS = REPO / "misc" / "tests" / "tasks"
STACKELBERG = "stackelberg-aaai18/aaai18-no-mystery-robustness-rs42-tc1"


def follower_task(problem: str):
    """A shared nomystery Stackelberg task's follower part (the agent's task), or skip."""
    from adversarial_translate.adversary import threat_model
    from adversarial_translate.adversary.attack import parse
    root = benchmarks_root()
    folder = root / STACKELBERG if root else None
    if folder is None or not (folder / problem).is_file():
        pytest.skip("shared Stackelberg benchmarks not found")
    task = translate(folder / "domain.pddl", folder / problem)
    threat_model.build(task, parse("k=0,method=exact"))
    return task


def removal_sets(count: int, operators: int, seed: int) -> list[frozenset[int]]:
    rng = random.Random(seed)
    return [frozenset()] + [frozenset(rng.sample(range(operators), rng.randint(1, max(1, 2 * operators // 3))))
                            for _ in range(count)]


def small_tasks():
    return [translate(DOMAIN, AIR_CARGO / "p02.pddl"), translate(ROADS / "roads-domain.pddl", ROADS / "roads.pddl")]


def test_native_library_in_use():
    assert H2Reachability(small_tasks()[0]).native


@pytest.mark.parametrize("index", [0, 1])
def test_cpp_equals_python_and_dead_ends_are_unsolvable(index):
    task = small_tasks()[index]
    h2 = H2Reachability(task)
    oracle = Oracle(task, from_text("astar(blind())"), Budget(120), jobs=1)
    dead_seen = alive_seen = 0
    try:
        for removed in removal_sets(40, len(task.operators), seed=index):
            alive = [op not in removed for op in range(len(task.operators))]
            dead = h2.dead_end(removed)
            assert dead == h2._dead_end_python(alive), sorted(removed)
            if dead:
                dead_seen += 1
                assert oracle.solve(removed).unsolvable, sorted(removed)  # never a false "no plan"
            else:
                alive_seen += 1
    finally:
        oracle.close()
    assert dead_seen and alive_seen  # both answers were exercised


def test_stronger_than_the_relaxation_and_agrees_with_fd_hm():
    task = follower_task("prob04.pddl")  # the follower runs out of fuel: unsolvable, h^max finite
    assert RelaxedTask(task).goal_reachable(frozenset())
    assert H2Reachability(task).dead_end()
    oracle = Oracle(task, from_text("astar(hm(m=2), bound=0)"), Budget(120), jobs=1)
    try:
        run = oracle.run_binary(frozenset(), ["--search", "astar(hm(m=2), bound=0)"], 120)
    finally:
        oracle.close()
    assert "Initial state is a dead end." in run.stdout
    solvable = follower_task("prob01.pddl")
    assert not H2Reachability(solvable).dead_end()


def test_dead_ends_remember_supersets_and_subsets():
    task = small_tasks()[1]
    h2 = H2Reachability(task)
    dead = next(r for r in removal_sets(60, len(task.operators), seed=7) if h2.dead_end(r))
    memo = DeadEnds(task)
    assert memo.is_dead(dead) and memo.computed == 1
    assert memo.is_dead(dead | {0, 1}) and memo.computed == 1  # a superset: known without computing
    assert not memo.is_dead(frozenset()) and memo.computed == 2
    assert not memo.is_dead(frozenset()) and memo.computed == 2


def test_unsupported_tasks_are_never_claimed_dead():
    """Axioms or conditional effects: h^2 as written would not be safe, so it answers 'not proved'."""
    from test_native_heuristics import BRIEFCASE_DOMAIN, BRIEFCASE_PROBLEM
    import tempfile
    from pathlib import Path
    with tempfile.TemporaryDirectory() as folder:
        domain, problem = Path(folder, "d.pddl"), Path(folder, "p.pddl")
        domain.write_text(BRIEFCASE_DOMAIN)
        problem.write_text(BRIEFCASE_PROBLEM)
        task = translate(domain, problem)
    h2 = H2Reachability(task)
    assert not h2.supported
    assert not h2.dead_end(frozenset(range(len(task.operators))))
    assert not DeadEnds(task).available
