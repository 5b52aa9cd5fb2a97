"""Constant variables dropped from a task: every attacked optimum stays what it was, checked with FD's search."""

from __future__ import annotations

import copy
import itertools

from fast_downward.translate.sas_tasks import (SASAxiom, SASGoal, SASInit, SASMutexGroup, SASOperator, SASTask,
                                               SASVariables)

from adversarial_translate.adversary import stackelberg
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.core.constant_variables import constant_variables, drop_constant_variables
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from conftest import translate


def small_task() -> SASTask:
    """v0 is written (the goal), v1 and v2 are constants (initially 0); v3 is derived from v1."""
    variables = SASVariables([2, 2, 3, 2], [-1, -1, -1, 0],
                             [[f"v{var}={value}" for value in range(size)] for var, size in enumerate([2, 2, 3, 2])])
    operators = [SASOperator("(go)", [(1, 0)], [(0, 0, 1, [])], 1),
                 SASOperator("(never)", [(2, 1)], [(0, 0, 1, [])], 1),
                 SASOperator("(maybe)", [], [(0, 0, 1, [(2, 0)]), (0, 0, 1, [(2, 2)])], 1)]
    return SASTask(variables, [SASMutexGroup([(1, 0), (2, 0)]), SASMutexGroup([(0, 0), (0, 1), (2, 1)])],
                   SASInit([0, 0, 0, 0]), SASGoal([(0, 1)]), operators, [SASAxiom([(1, 0)], (3, 1))], False)


def test_constants_go_with_their_preconditions_and_operators_needing_another_value():
    task = small_task()
    assert constant_variables(task) == {1, 2}
    assert [op.name for op in task.operators] == ["(go)", "(maybe)", "(never)"]  # SASTask sorts them
    position = drop_constant_variables(task)
    assert task.variables.ranges == [2, 2] and task.init.values == [0, 0] and task.goal.pairs == [(0, 1)]
    assert [op.name for op in task.operators] == ["(go)", "(maybe)"]
    assert position == [0, 1, None]
    go, maybe = task.operators
    assert go.prevail == [] and go.pre_post == [(0, 0, 1, [])]
    assert maybe.pre_post == [(0, 0, 1, [])]  # the effect under v2=2 never fires; under v2=0 it always does
    assert [(a.condition, a.effect) for a in task.axioms] == [([], (1, 1))]
    assert [group.facts for group in task.mutexes] == [[(0, 0), (0, 1)]]
    assert constant_variables(task) == set()


ROADS = [(0, 1), (1, 5), (0, 2), (2, 3), (3, 5), (1, 2), (2, 4), (4, 3)]
DOMAIN = """(define (domain roads-stackelberg) (:requirements :strips :typing) (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place) (enabled_drive ?a ?b - place))
  (:action attack_drive :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b) (enabled_drive ?a ?b)) :effect (and (at ?b) (not (at ?a))))
  (:action fix_close :parameters (?a ?b - place)
    :precondition (enabled_drive ?a ?b) :effect (not (enabled_drive ?a ?b))))"""


def roads(tmp_path):
    """A Stackelberg task as the peer's compiler writes them: each drive needs a fact only its fix_ deletes."""
    facts = " ".join(f"(road l{a} l{b}) (enabled_drive l{a} l{b})" for a, b in ROADS)
    (tmp_path / "domain.pddl").write_text(DOMAIN)
    (tmp_path / "p.pddl").write_text(f"""(define (problem r) (:domain roads-stackelberg)
      (:objects {' '.join(f'l{i}' for i in range(6))} - place)
      (:init (at l0) {facts}) (:goal (at l5)))""")
    return translate(tmp_path / "domain.pddl", tmp_path / "p.pddl")


def test_a_followers_optima_under_every_pair_of_leader_actions_are_those_of_the_unsimplified_follower(
        monkeypatch, tmp_path):
    full = roads(tmp_path)
    simplified = copy.deepcopy(full)
    units = stackelberg.split_task(simplified)
    assert constant_variables(simplified) == set()
    kept = copy.deepcopy(full)
    monkeypatch.setattr(stackelberg, "drop_constant_variables", lambda task: list(range(len(task.operators))))
    kept_units = stackelberg.split_task(kept)
    assert [u.name for u in units] == [u.name for u in kept_units] and len(units) == len(ROADS)
    assert len(simplified.variables.ranges) == len(kept.variables.ranges) - len(ROADS)
    sets = [s for size in range(4) for s in itertools.combinations(range(len(units)), size)]
    optima = []
    for task, unit_list in ((simplified, units), (kept, kept_units)):
        oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=2)
        removals = [frozenset().union(*(unit_list[i].operators for i in s)) for s in sets]
        optima.append([(r.status, r.cost) for r in oracle.solve_many(removals)])
        oracle.close()
    assert optima[0] == optima[1]
    assert {cost for _, cost in optima[0]} == {2.0, 3.0, 4.0, 5.0, None}  # 0-1-5, 0-2-3-5, 0-2-4-3-5, 0-1-2-4-3-5, none
