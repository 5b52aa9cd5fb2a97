"""Attack surfaces: which grounded operators the adversary controls, written as PDDL-like patterns.

`(drive-truck * * *)(fly * * jfk)` admits every drive-truck operator and every fly into jfk. A
pattern names an action schema and one object or `*` per parameter; PDDL names are case-insensitive.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Sequence

from ...errors import SpecError

_ATOM = re.compile(r"\(([^()]*)\)")
Pattern = tuple[str, tuple[str, ...]]


def parse_patterns(text: str) -> list[Pattern]:
    """`(fly * * jfk)(load c1 * *)` -> [("fly", ("*", "*", "jfk")), ...]; SpecError if unreadable."""
    found = [tuple(m.lower().split()) for m in _ATOM.findall(text)]
    leftover = _ATOM.sub(" ", text).strip()
    if leftover or not found or any(not atom for atom in found):
        raise SpecError(f"cannot read surface patterns from {text!r} (write them as (drive-truck * * *))")
    return [(atom[0], tuple(atom[1:])) for atom in found]


def read_patterns(path: str) -> str:
    """The patterns in a surface file (one or more per line, `;` comments)."""
    try:
        lines = Path(path).read_text().splitlines()
    except (OSError, UnicodeDecodeError) as error:
        raise SpecError(f"cannot read surface-file {path}: {getattr(error, 'strerror', None) or error}") from None
    return " ".join(line.split(";", 1)[0] for line in lines)


def split_name(name: str) -> Pattern:
    """`(unload c5 p2 phx)` -> ("unload", ("c5", "p2", "phx"))."""
    tokens = name.strip().strip("()").lower().split()
    return (tokens[0] if tokens else ""), tuple(tokens[1:])


def matches(pattern: Pattern, name: Pattern) -> bool:
    schema, args = pattern
    return schema == name[0] and len(args) == len(name[1]) and all(
        a == "*" or a == b for a, b in zip(args, name[1]))


def admitted(patterns: Sequence[Pattern], names: Sequence[str], noun: str = "grounded operator") -> list[int]:
    """Indices of the named things (operators or facts, `noun` in errors) some pattern admits; SpecError
    for a pattern whose schema nothing has or that matches nothing (a typo would otherwise admit nothing)."""
    split = [split_name(name) for name in names]
    schemas = {schema for schema, _ in split}
    chosen: set[int] = set()
    for pattern in patterns:
        if pattern[0] not in schemas:
            raise SpecError(f"surface pattern ({' '.join((pattern[0], *pattern[1]))}) names {pattern[0]!r}, "
                            f"which no {noun} has; known: {', '.join(sorted(schemas))}")
        hits = {i for i, name in enumerate(split) if matches(pattern, name)}
        if not hits:
            raise SpecError(f"surface pattern ({' '.join((pattern[0], *pattern[1]))}) matches no {noun}")
        chosen |= hits
    return sorted(chosen)
