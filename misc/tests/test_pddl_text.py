"""PDDL text as trees (export/pddl_text.py): what it reads, what it refuses, and that writing keeps the meaning."""

from __future__ import annotations

import pytest

from adversarial_translate.export import pddl_text
from conftest import AIR_CARGO, DOMAIN


def test_written_text_reads_back_as_the_same_tree():
    for path in (DOMAIN, AIR_CARGO / "p06.pddl"):
        tree = pddl_text.parse(path.read_text())
        assert pddl_text.parse(pddl_text.write(tree)) == tree


def test_case_and_comments_carry_no_meaning():
    tree = pddl_text.parse("(DEFINE (Problem P) ; a comment (with parentheses\n (:INIT (At A)))")
    assert tree == ["define", ["problem", "p"], [":init", ["at", "a"]]]


@pytest.mark.parametrize("text, message", [("(define (domain d)", "not closed"), ("(define))", "unbalanced"),
                                           ("(domain d)", "one \\(define")])
def test_broken_text_is_one_clear_error(text, message):
    with pytest.raises(pddl_text.PddlSyntaxError, match=message):
        pddl_text.parse(text)


def test_keyword_values_are_replaced_or_inserted_in_place():
    action = [":action", "a", ":parameters", ["?x"], ":effect", ["p", "?x"]]
    pddl_text.set_keyword_value(action, ":precondition", ["q", "?x"], after=":parameters")
    assert action == [":action", "a", ":parameters", ["?x"], ":precondition", ["q", "?x"], ":effect", ["p", "?x"]]
    pddl_text.set_keyword_value(action, ":precondition", ["r"], after=":parameters")
    assert pddl_text.keyword_value(action, ":precondition") == ["r"]
    assert pddl_text.variables(["?a", "?b", "-", "t", "?c"]) == ["?a", "?b", "?c"]
