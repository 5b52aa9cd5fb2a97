"""The `--adversary` SPEC: comma-separated key=value pairs, validated against the chosen method.

Values may hold commas inside parentheses, brackets or quotes, so that planner strings such as
`planner="lazy_greedy([hff, hcea], preferred=[hff, hcea])"` survive.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

from ...errors import SpecError
from .splitting import UnbalancedError, split_top_level


@dataclass(frozen=True)
class Key:
    """One SPEC key: its parser, default and a help line."""

    name: str
    parse: Callable[[str], Any]
    default: Any = None
    help: str = ""


_INTEGER = re.compile(r"[+-]?[0-9]+")  # ASCII digits only: no `2_0`, no other scripts' digits
_NUMBER = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?|[+-]?(inf|infinity|nan)", re.IGNORECASE)


def integer(text: str) -> int:
    """A whole number written in ASCII digits (Python's int() also takes `2_0` and `٣`)."""
    if not _INTEGER.fullmatch(text.strip()):
        raise ValueError(f"expected an integer, got {text!r}")
    return int(text)


def non_negative_int(text: str) -> int:
    value = integer(text)
    if value < 0:
        raise ValueError(f"must be >= 0, got {value}")
    return value


def positive_int(text: str) -> int:
    value = non_negative_int(text)
    if value == 0:
        raise ValueError("must be >= 1")
    return value


def window_size(text: str) -> int:
    """States per window: at least 2 (a window holds at least one operator)."""
    value = integer(text)
    if value < 2:
        raise ValueError(f"must be >= 2 (states per window, one operator between two), got {value}")
    return value


def positive_float(text: str) -> float:
    """A finite number > 0 (not nan, not inf), in ASCII digits (float() also takes `2_0` and `１`)."""
    if not _NUMBER.fullmatch(text.strip()):
        raise ValueError(f"expected a number, got {text!r}")
    value = float(text)
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"must be a finite number > 0, got {text!r}")
    return value


def choice(*options: str) -> Callable[[str], str]:
    def parse(text: str) -> str:
        if text not in options:
            raise ValueError(f"expected one of {', '.join(options)}, got {text!r}")
        return text
    return parse


def text_value(text: str) -> str:
    if not text:
        raise ValueError("must not be empty")
    return text


COMMON_KEYS: tuple[Key, ...] = (
    Key("k", non_negative_int, None, "budget: operators to remove, or cost units with unit costs (required)"),
    Key("method", str, None, "attack method"),
    Key("seed", integer, 0, "random seed"),
    Key("time-limit", positive_float, None, "seconds for the attack (default: the translate budget)"),
    Key("mode", choice("offline", "online"), "offline",
        "online: the agent executes its plan and the adversary removes units as it goes (keys: threat, steps, ...)"),
    Key("pddl", choice("negative", "positive"), "negative",
        "the attacked PDDL's and UP problem's blocking: negative preconditions, or positive allowed-* facts"),
)


@dataclass
class AdversarySpec:
    """A parsed, validated SPEC."""

    text: str
    method: str
    k: int
    seed: int
    time_limit: float | None
    options: dict[str, Any] = field(default_factory=dict)

    def get(self, key: str) -> Any:
        return self.options[key]


def split_pairs(text: str) -> list[tuple[str, str]]:
    """Split `a=1,b="x, y",c=f(1,2)` at top-level commas into (key, value) pairs."""
    try:
        pieces = split_top_level(text, unquote=True, strict=True)
    except UnbalancedError as error:
        raise SpecError(str(error)) from None
    pairs = []
    for piece in pieces:
        piece = piece.strip()
        if not piece:
            continue
        if "=" not in piece:
            raise SpecError(f"expected key=value, got {piece!r}")
        key, value = piece.split("=", 1)
        pairs.append((key.strip(), value.strip()))
    return pairs


def parse_spec(text: str, methods: Sequence[str], keys_of: Callable[[str], Sequence[Key]],
               default_method: str) -> AdversarySpec:
    """Parse SPEC against the known method names and the keys of the chosen one (`keys_of(name)`)."""
    pairs = split_pairs(text)
    raw: dict[str, str] = {}
    for key, value in pairs:
        if key in raw:
            raise SpecError(f"key {key!r} given twice")
        raw[key] = value
    method = raw.get("method", default_method)
    if method not in methods:
        raise SpecError(f"unknown method {method!r}; valid methods: {', '.join(sorted(methods))}")
    keys = {key.name: key for key in (*COMMON_KEYS, *keys_of(method))}
    unknown = [key for key in raw if key not in keys]
    if unknown:
        raise SpecError(f"unknown key {unknown[0]!r} for method {method}; "
                        f"valid keys: {', '.join(keys)}")
    if "k" not in raw:
        raise SpecError(f"k=INT is required; valid keys: {', '.join(keys)}")
    values: dict[str, Any] = {}
    for name, key in keys.items():
        if name in raw:
            try:
                values[name] = key.parse(raw[name])
            except ValueError as error:
                raise SpecError(f"bad value for {name}: {error}") from None
        else:
            values[name] = key.default
    return AdversarySpec(
        text=text, method=method, k=values.pop("k"), seed=values.pop("seed"),
        time_limit=values.pop("time-limit"),
        options={name: value for name, value in values.items() if name != "method"})
