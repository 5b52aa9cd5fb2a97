"""Splitting at top-level commas: the one splitter for SPEC strings and FD search strings.

Commas inside brackets or quotes do not split, so `planner="lazy_greedy([hff, hcea])"` and
`lazy_greedy([hff, hcea], preferred=[hff, hcea])` survive whole.
"""

from __future__ import annotations


class UnbalancedError(ValueError):
    """Quotes or brackets left open (or closed too often)."""


def split_top_level(text: str, unquote: bool = False, strict: bool = False) -> list[str]:
    """The pieces of `text` between top-level commas.

    unquote: drop the quote characters (their content stays). strict: raise UnbalancedError
    when quotes or brackets do not balance; otherwise a piece of a larger string (say, the
    arguments after an opening bracket) is split as far as it goes."""
    pieces: list[str] = []
    depth, quote, current = 0, "", []
    for char in text:
        if quote:
            if char == quote:
                quote = ""
                if not unquote:
                    current.append(char)
            else:
                current.append(char)
            continue
        if char in "\"'":
            quote = char
            if not unquote:
                current.append(char)
        elif char in "([{":
            depth += 1
            current.append(char)
        elif char in ")]}":
            depth -= 1
            current.append(char)
        elif char == "," and depth == 0:
            pieces.append("".join(current))
            current = []
        else:
            current.append(char)
    if strict and (quote or depth != 0):
        raise UnbalancedError(f"unbalanced quotes or brackets in {text!r}")
    pieces.append("".join(current))
    return pieces
