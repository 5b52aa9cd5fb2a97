"""The one translate function: FD's translator on odd PDDL raises TranslateError, one line, never exits."""

from __future__ import annotations

import re

import pytest

from adversarial_translate.errors import TranslateError
from adversarial_translate.translation import is_trivially_unsolvable, translate
from conftest import AIR_CARGO, DOMAIN

PROBLEM = (AIR_CARGO / "p02.pddl").read_text()
GOAL = PROBLEM.index("(:goal")


@pytest.mark.parametrize("problem,message", [
    ("", "empty or ends too early"),
    (PROBLEM.replace("(:objects ", "(:objects zz - nosuchtype ", 1), "undefined name 'nosuchtype'"),
    (PROBLEM[:GOAL] + re.sub(r"\(at (\w+) ", r"(at (\1) ", PROBLEM[GOAL:], count=1), "malformed PDDL"),
    ("(define (problem p) (:domain air-cargo)", "cannot"),
    ("\x00\xff binary", "cannot"),
])
def test_odd_problems_are_one_line_translate_errors(tmp_path, problem, message):
    path = tmp_path / "p.pddl"
    path.write_text(problem, errors="surrogateescape")
    with pytest.raises(TranslateError, match=re.escape(message)) as raised:
        translate(DOMAIN, path)
    assert "\n" not in str(raised.value)


def test_directories_and_missing_files(tmp_path):
    with pytest.raises(TranslateError, match="is a directory"):
        translate(tmp_path, AIR_CARGO / "p02.pddl")
    with pytest.raises(TranslateError, match="no such file"):
        translate(DOMAIN, tmp_path / "missing.pddl")


def test_an_unsolvable_task_and_an_empty_goal_are_told_apart(tmp_path):
    (tmp_path / "d.pddl").write_text("(define (domain d) (:predicates (a) (b)) "
                                     "(:action go :parameters () :precondition (a) :effect (b)))")
    (tmp_path / "unsolvable.pddl").write_text("(define (problem u) (:domain d) (:init) (:goal (b)))")
    (tmp_path / "empty.pddl").write_text("(define (problem e) (:domain d) (:init) (:goal (and)))")
    assert is_trivially_unsolvable(translate(tmp_path / "d.pddl", tmp_path / "unsolvable.pddl"))
    assert not is_trivially_unsolvable(translate(tmp_path / "d.pddl", tmp_path / "empty.pddl"))
