"""PDDL as nested lists of lower-case tokens: read, find sections, write back.

The attacked PDDL is the user's own domain and problem with a few additions, so we edit the
user's text as a tree rather than rebuild it from FD's parsed task (which normalizes it beyond
recognition). PDDL is case-insensitive and comments carry no meaning: both are dropped.
"""

from __future__ import annotations

import re
from typing import Iterator, Union

from ..errors import TranslateError

SExpr = Union[str, list["SExpr"]]

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


class PddlSyntaxError(TranslateError):
    """PDDL text whose parentheses do not balance, or that is not one (define ...) form."""


def parse(text: str, what: str = "PDDL") -> list[SExpr]:
    """The one top-level form of `text` (a `(define ...)`), as nested lists."""
    stack: list[list[SExpr]] = [[]]
    for line in text.splitlines():
        for token in _TOKEN.findall(line.split(";", 1)[0].lower()):
            if token == "(":
                stack.append([])
            elif token == ")":
                if len(stack) == 1:
                    raise PddlSyntaxError(f"{what}: unbalanced ')'")
                done = stack.pop()
                stack[-1].append(done)
            else:
                stack[-1].append(token)
    if len(stack) != 1:
        raise PddlSyntaxError(f"{what}: {len(stack) - 1} '(' not closed")
    forms = stack[0]
    if len(forms) != 1 or not isinstance(forms[0], list) or forms[0][:1] != ["define"]:
        raise PddlSyntaxError(f"{what}: expected one (define ...) form")
    return forms[0]


def atom(text: str) -> tuple[str, ...]:
    """`(at t1 a)` -> ("at", "t1", "a"): FD's names of grounded operators and facts."""
    tokens = _TOKEN.findall(text.lower())
    if len(tokens) < 3 or tokens[0] != "(" or tokens[-1] != ")" or "(" in tokens[1:-1] or ")" in tokens[1:-1]:
        raise ValueError(f"not a ground atom: {text!r}")
    return tuple(tokens[1:-1])


def sections(form: list[SExpr], keyword: str) -> Iterator[list[SExpr]]:
    """The sub-forms of a (define ...) that start with `keyword` (":action", ":init", ...)."""
    for part in form[1:]:
        if isinstance(part, list) and part[:1] == [keyword]:
            yield part


def section(form: list[SExpr], keyword: str) -> list[SExpr] | None:
    return next(sections(form, keyword), None)


def keyword_value(form: list[SExpr], keyword: str) -> SExpr | None:
    """In `(:action a :parameters (...) :precondition P ...)`, the value after `keyword`."""
    for position in range(1, len(form) - 1):
        if form[position] == keyword:
            return form[position + 1]
    return None


def set_keyword_value(form: list[SExpr], keyword: str, value: SExpr, after: str) -> None:
    """Replace the value after `keyword`, or insert `keyword value` after the value of `after`."""
    for position in range(1, len(form) - 1):
        if form[position] == keyword:
            form[position + 1] = value
            return
    anchor = next((p for p in range(1, len(form) - 1) if form[p] == after), None)
    position = 2 if anchor is None else anchor + 2
    form[position:position] = [keyword, value]


def variables(parameters: list[SExpr]) -> list[str]:
    """The variables of a typed list `(?a ?b - t ?c)`."""
    return [p for p in parameters if isinstance(p, str) and p.startswith("?")]


def inline(expr: SExpr) -> str:
    if isinstance(expr, str):
        return expr
    return "(" + " ".join(inline(part) for part in expr) + ")"


def _block(expr: SExpr, indent: int, width: int = 100) -> str:
    """One expression, on one line if it fits, else its parts one per line, indented."""
    flat = inline(expr)
    if isinstance(expr, str) or len(flat) + indent <= width:
        return flat
    pad = " " * (indent + 2)
    words = 1  # the head and the plain names after it stay on the first line: `(:action fly`
    while words < len(expr) and isinstance(expr[words], str) and not expr[words].startswith(":"):
        words += 1
    rest = expr[words:]
    lines = ["(" + " ".join(inline(part) for part in expr[:words])]
    position = 0
    while position < len(rest):
        part = rest[position]
        if isinstance(part, str) and part.startswith(":") and position + 1 < len(rest):
            value = _block(rest[position + 1], indent + 2 + len(part) + 1, width)
            lines.append(f"{pad}{part} {value}")
            position += 2
        else:
            lines.append(pad + _block(part, indent + 2, width))
            position += 1
    return "\n".join(lines) + ")"


def write(form: list[SExpr]) -> str:
    """The text of a (define ...) form: one section per paragraph, long forms broken by nesting."""
    head = " ".join(inline(part) for part in form[:2])
    body = "\n".join("  " + _block(part, 2) for part in form[2:])
    return f"({head}\n{body}\n)\n"
