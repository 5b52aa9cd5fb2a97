"""`--adversary` SPEC strings and command-line values, each with whether it must be refused.

What a key accepts is written down here from the README, not read from the code under test, so
the fuzzer notices when the code accepts more than documented (NaN, `2_0`, non-ASCII digits).
Key names and methods come from the registry, so a new key is fuzzed as free text at once.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

# What a key accepts: a kind below, or a tuple of the allowed words.
KEY_KINDS: dict[str, str | tuple[str, ...]] = {
    "k": "count", "seed": "int", "time-limit": "seconds", "jobs": "positive",
    "planner-time": "seconds", "cut-time": "seconds", "search-time": "seconds", "window": "positive",
    "expansions": "positive", "tasks": "positive", "goal-size": "positive", "planner": "planner",
    "fallback": "fallback", "planner-alias": "alias", "ops": "ops", "ops-file": "file", "table": "file",
    "search": ("bfs", "astar", "gbfs"), "h": ("blind", "goalcount", "add", "ff"),
    "select": ("auto", "first", "plan", "damage"), "verify": "count",
    "cut": ("landmark", "none"), "damage": ("relaxed", "none"), "threat": ("auto", "blackbox", "agent-heuristic"),
    "fill": ("auto", "none", "damage", "bruteforce", "random-plan"), "pddl": ("negative", "positive"),
    "steps": "positive", "horizon": "positive", "simulate": "positive", "depth": "positive",
    "keep": ("any", "solvable"),
}
# mode=online: its own keys, and `threat` names its three threat models there
ONLINE_KEY_KINDS: dict[str, str | tuple[str, ...]] = {"threat": ("informed", "agent-heuristic", "blackbox")}
# Values that are fine for a kind; small, so a valid case stays short.
VALID: dict[str, list[str]] = {
    "count": ["0", "1", "1", "2", "3", "99999999999999999999"],
    "int": ["0", "1", "-5", "123456789012345678901234567890"],
    "seconds": ["0.5", "1", "2", "1.5"],
    "positive": ["1", "2", "3"],
    "planner": ["astar(blind())", "astar(lmcut())", "eager_greedy([ff()])",
                '"lazy_greedy([ff(), add()], preferred=[ff()])"', "lama-first", "symbolic()"],
    "fallback": ["lama-first", "none", "astar(blind())"],
    "alias": ["lama-first"],
    "ops": ["(load c1 p1 sfo)", "(fly p1 sfo jfk)(unload c1 p1 jfk)", "(LOAD C1 P1 SFO)"],
    "file": [],  # filled by the case (a file in its run directory)
}
# Numbers no documented key accepts: not plain decimal ASCII, or not a number at all.
_NOT_NUMBERS = ["nan", "NaN", "-nan", "2_0", "\u0663", "\uff11", "\u00bd", "0x10", "", "abc", "1 2",
                "True", "None", "1e", "--1", "\u0661\u0660"]
INVALID: dict[str, list[str]] = {
    "count": _NOT_NUMBERS + ["-1", "1.5", "1e3", "inf", "+inf", "-0.0"],
    "int": _NOT_NUMBERS + ["1.5", "inf", "1e3"],
    "seconds": _NOT_NUMBERS + ["-1", "0", "-0", "-inf", "-1e-9"],
    "positive": _NOT_NUMBERS + ["0", "-1", "1.5", "inf", "-99999999999999999999"],
    "planner": ["astar(foo())", "astar(", "foo", "astar(blind()))", "", "lazy_greedy([hff], preferred=[hff])",
                "astar(lmcut(),", "!!!", "astar(blind(), bound=x)", "symbolic(bound=3)", "symbolic("],
    "fallback": ["astar(foo())", "", "nonsense("],
    "alias": ["no-such-alias", ""],
    "ops": ["(no-such-op c1)", "", "((", "(load c1 p1 sfo", "load c1 p1 sfo)"],
    "file": [""],
}
# Values whose fate the README leaves open: run them, but expect no particular code.
UNCERTAIN = ["inf", "1e400", "+1", " 7", "00", "1.0", "-0"]


@dataclass
class Spec:
    """A SPEC string, the files it names (relative path -> bytes) and whether it must give 36."""

    text: str
    what: list[str] = field(default_factory=list)
    invalid: bool = False
    files: dict[str, bytes] = field(default_factory=dict)


def _quote(rng: random.Random, value: str) -> str:
    if "," in value and not value.startswith(('"', "'")) and rng.random() < 0.9:
        return f'"{value}"'
    return value


def _value(rng: random.Random, key: str, spec: Spec, file_value: str | None,
           kinds: dict[str, str | tuple[str, ...]] | None = None) -> str:
    kind = (kinds or {}).get(key, KEY_KINDS.get(key))
    roll = rng.random()
    if kind is None:  # a key this table does not know: free text, fate open
        return rng.choice(["1", "x", "nan", "astar(blind())"])
    if isinstance(kind, tuple):
        if roll < 0.25:
            spec.invalid = True
            bad = rng.choice(["foo", "", kind[0].upper(), kind[0] + "x"])
            spec.what.append(f"{key}={bad!r} (not one of {'/'.join(kind)})")
            return bad
        return rng.choice(kind)
    if roll < 0.3:
        bad = rng.choice(INVALID[kind])
        spec.invalid = True
        spec.what.append(f"{key}={bad!r} (invalid {kind})")
        return bad
    if roll < 0.36 and kind in ("count", "int", "seconds", "positive"):
        odd = rng.choice(UNCERTAIN)
        spec.what.append(f"{key}={odd!r} (undocumented)")
        return odd
    if kind == "file":
        return file_value or "missing-file"
    return rng.choice(VALID[kind])


def _structure(rng: random.Random, pairs: list[str], spec: Spec, methods: list[str]) -> list[str]:
    """Break the SPEC's shape: unknown keys or methods, duplicates, quotes and brackets."""
    kind = rng.choice(["unknown-key", "unknown-method", "no-k", "duplicate", "no-equals", "open-quote",
                       "open-bracket", "close-bracket", "empty-key", "double-equals", "upper-key", "empty"])
    spec.invalid = True
    spec.what.append(kind)
    if kind == "unknown-key":
        return pairs + [f"{rng.choice(['foo', 'K', 'time_limit', 'planner_time', 'seeds'])}=1"]
    if kind == "unknown-method":
        bad = rng.choice(["foo", "Window", "brute-force", "", "window,", "landmarks"])
        if bad == "window,":  # the comma makes `method=window` and an empty piece: valid after all
            spec.invalid, spec.what[-1] = False, "method=window with a trailing comma"
        return [p for p in pairs if not p.startswith("method=")] + [f"method={bad}"]
    if kind == "no-k":
        return [p for p in pairs if not p.startswith("k=")] or ["seed=1"]
    if kind == "duplicate":
        return pairs + [rng.choice(pairs)]
    if kind == "no-equals":
        return pairs + [rng.choice(["k", "astar(blind())", "1"])]
    if kind == "open-quote":
        return pairs + [rng.choice(['planner="astar(blind())', "seed='1", 'x="'])]
    if kind == "open-bracket":
        return pairs + ["planner=astar(blind()"]
    if kind == "close-bracket":
        return [pairs[0] + ")"] + pairs[1:]
    if kind == "empty-key":
        return pairs + ["=1"]
    if kind == "double-equals":
        return [p.replace("=", "==", 1) for p in pairs]
    if kind == "upper-key":
        return [p.upper() for p in pairs]
    return []


def online_spec(rng: random.Random, keys: list[str]) -> Spec:
    """A `mode=online` SPEC: its keys (`keys`), sometimes a method (which mode=online refuses)."""
    out = Spec("")
    pairs = [f"k={_value(rng, 'k', out, None)}", "mode=online"]
    for key in rng.sample(keys, min(len(keys), rng.choice([0, 1, 2, 3]))):
        pairs.append(f"{key}={_quote(rng, _value(rng, key, out, None, ONLINE_KEY_KINDS))}")
    if rng.random() < 0.1:
        out.invalid = True
        out.what.append("method= with mode=online")
        pairs.append("method=window")
    if rng.random() < 0.3:
        pairs.append(f"time-limit={_value(rng, 'time-limit', out, None)}")
    rng.shuffle(pairs)
    out.text = ",".join(pairs)
    return out


def spec(rng: random.Random, methods: list[str], keys_of: dict[str, list[str]],
         files: dict[str, tuple[str, bytes]]) -> Spec:
    """A SPEC for the air-cargo p02 task; `files` maps a key (table, ops-file) to a name and content;
    `keys_of["online"]`, when given, are the keys of mode=online SPECs (a tenth of the SPECs)."""
    if "online" in keys_of and rng.random() < 0.1:
        return online_spec(rng, keys_of["online"])
    out = Spec("")
    method = rng.choice(methods + [None])
    pairs = [f"k={_value(rng, 'k', out, None)}"]
    if method is not None:
        pairs.append(f"method={method}")
    keys = keys_of.get(method or "window", [])
    for key in rng.sample(keys, min(len(keys), rng.choice([0, 0, 1, 1, 2, 3]))):
        name = files.get(key, (None, b""))[0]
        if name is not None:
            out.files[name] = files[key][1]
        pairs.append(f"{key}={_quote(rng, _value(rng, key, out, name))}")
    if rng.random() < 0.5:
        pairs.append(f"time-limit={_value(rng, 'time-limit', out, None)}")
    if rng.random() < 0.3:
        pairs.append(f"seed={_value(rng, 'seed', out, None)}")
    if rng.random() < 0.15:
        pairs.append(f"pddl={_value(rng, 'pddl', out, None)}")
    if rng.random() < 0.25:
        pairs = _structure(rng, pairs, out, methods)
    rng.shuffle(pairs)
    out.text = ",".join(pairs)
    if rng.random() < 0.05:
        out.text = rng.choice([" " + out.text + " ", out.text + ",", out.text.replace(",", " , ")])
    return out


# Command-line values: (valid small values, values the command must refuse with 36).
INT_BAD = ["-1", "nan", "inf", "", "abc", "1.5", "2_0", "\u0663", "1e3", "0x10", "--", "-99999999999999999999"]
FLOAT_BAD = ["nan", "-nan", "", "abc", "2_0", "\u0663", "0x10", "--", "-inf", "inf", "1e400"]


def option_value(rng: random.Random, valid: list[str], invalid: list[str]) -> tuple[str, bool]:
    """A value for one option: (text, must be refused)."""
    if rng.random() < 0.55 and invalid:
        return rng.choice(invalid), True
    return rng.choice(valid), False
