"""Mutations of data files: JSON window tables (ours and the maze's) and maze maps and scenarios.

Each returns the new bytes, what was done, and whether the file is certainly unusable (so the
command must refuse it with its documented code) or only odd (any documented code will do).
"""

from __future__ import annotations

import copy
import json
import random
from typing import Any

from .pddl_mutators import DIRECTORY, MISSING, FileInput, _garbage

_WRONG = [None, 0, -1, "four", [], {}, True, 1e308, float("nan"), 10 ** 30, [[1]], "", "\u0663"]


def _paths(data: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path (keys and indices) to a node of the JSON tree."""
    out = [prefix]
    if isinstance(data, dict):
        for key, value in data.items():
            out += _paths(value, prefix + (key,))
    elif isinstance(data, list):
        for index, value in enumerate(data[:4]):  # a few entries are enough
            out += _paths(value, prefix + (index,))
    return out


def _set(data: Any, path: tuple, value: Any) -> Any:
    if not path:
        return value
    node = data
    for step in path[:-1]:
        node = node[step]
    node[path[-1]] = value
    return data


def _delete(data: Any, path: tuple) -> Any:
    node = data
    for step in path[:-1]:
        node = node[step]
    del node[path[-1]]
    return data


def text_damage(rng: random.Random, text: str) -> tuple[FileInput, str, bool]:
    """Whole-file damage any JSON reader must survive; True: certainly not a usable table."""
    kind = rng.choice(["truncate", "garbage", "empty", "deep", "bom", "utf16", "trailing", "missing",
                       "directory", "nul"])
    if kind == "truncate":
        cut = rng.randrange(max(1, len(text) - 1))
        return text[:cut].encode(), f"truncated at {cut}", True
    if kind == "garbage":
        return _garbage(rng), "binary garbage", True
    if kind == "empty":
        return b"", "empty file", True
    if kind == "deep":
        depth = rng.choice([1000, 100000])
        return ("[" * depth + "]" * depth).encode(), f"nested {depth} deep", True
    if kind == "bom":
        return b"\xef\xbb\xbf" + text.encode(), "UTF-8 BOM", False
    if kind == "utf16":
        return text.encode("utf-16"), "UTF-16", False
    if kind == "trailing":
        return (text + "\n}garbage").encode(), "trailing garbage", True
    if kind == "missing":
        return MISSING, "no such file", True
    if kind == "directory":
        return DIRECTORY, "a directory", True
    at = rng.randrange(len(text) + 1)
    return (text[:at] + "\0" + text[at:]).encode(), "NUL byte", False


def json_table(rng: random.Random, text: str, required: dict[tuple, Any],
               hot: tuple[tuple, ...] = ()) -> tuple[FileInput, str, bool]:
    """A mutated JSON table. `required`: paths whose change to any other value must be refused
    (the format marker, the schema version); `hot`: paths worth a wrong value more often than
    a random one (the window size, a count, a canonical form)."""
    if rng.random() < 0.25:
        return text_damage(rng, text)
    data = json.loads(text)
    what: list[str] = []
    refused = False
    for _ in range(rng.choice([1, 1, 2, 3])):
        roll = rng.random()
        if roll < 0.15 and hot and isinstance(data, dict):
            path = rng.choice(hot)
            value = rng.choice(_WRONG)
            try:
                data = _set(data, path, value)
            except (KeyError, IndexError, TypeError):
                continue
            what.append(f"{'.'.join(map(str, path))} = {value!r}")
            continue
        roll = rng.random()
        if roll < 0.2 and required and isinstance(data, dict):
            path = rng.choice(list(required))
            value = rng.choice([v for v in _WRONG if v != required[path]] + ["other-domain", 2])
            data = _set(data, path, value)
            what.append(f"{'.'.join(map(str, path))} = {value!r}")
            refused = True
            continue
        if roll < 0.3 and isinstance(data, dict):
            data = rng.choice([[], "table", 1, None, [data]])
            what.append(f"top level -> {type(data).__name__}")
            refused = True
            continue
        paths = [p for p in _paths(data) if p]
        if not paths:
            continue
        path = rng.choice(paths)
        if roll < 0.5:
            data = _delete(data, path)
            what.append(f"delete {'.'.join(map(str, path))}")
        elif roll < 0.6:
            value = copy.deepcopy(_get(data, path[:-1]))
            data = _set(data, path, value)
            what.append(f"{'.'.join(map(str, path))} = its parent")
        else:
            value = rng.choice(_WRONG)
            data = _set(data, path, value)
            what.append(f"{'.'.join(map(str, path))} = {value!r}")
    return json.dumps(data, indent=1).encode(), "; ".join(what), refused


def _get(data: Any, path: tuple) -> Any:
    for step in path:
        data = data[step]
    return data


# Maze files, as `maze-attack generate` writes them.
def maze_map(rng: random.Random, text: str) -> tuple[FileInput, str, bool]:
    """A mutated Moving AI .map (header lines, then `map`, then rows of `.`/`@`)."""
    if rng.random() < 0.2:
        return text_damage(rng, text)
    lines = text.splitlines()
    at = lines.index("map") if "map" in lines else 0
    kind = rng.choice(["height", "width", "drop-header", "row-short", "row-long", "drop-row", "add-row",
                       "terrain", "all-walls", "crlf", "swap-rows", "type", "blank-line"])
    refused = True
    if kind in ("height", "width"):
        value = rng.choice(["0", "-3", "abc", "99999999999", "nan", "", "1e3", "2_0", "\u0663"])
        lines = [f"{kind} {value}" if line.startswith(kind) else line for line in lines]
        kind = f"{kind} {value!r}"
    elif kind == "drop-header":
        gone = rng.randrange(at + 1)
        del lines[gone]
        refused = gone != 0  # without its `type` line a map still starts with `height`
    elif kind == "row-short":
        row = rng.randrange(at + 1, len(lines))
        lines[row] = lines[row][:-1]
    elif kind == "row-long":
        row = rng.randrange(at + 1, len(lines))
        lines[row] += "."
    elif kind == "drop-row":
        del lines[rng.randrange(at + 1, len(lines))]
    elif kind == "add-row":
        lines.append(lines[-1])
    elif kind == "terrain":
        row = rng.randrange(at + 1, len(lines))
        col = rng.randrange(len(lines[row]))
        char = rng.choice(["X", "\u00fc", "\t", "#", " ", "?"])
        lines[row] = lines[row][:col] + char + lines[row][col + 1:]
        kind = f"terrain {char!r}"
    elif kind == "all-walls":
        lines = lines[:at + 1] + ["@" * len(row) for row in lines[at + 1:]]
        refused = False  # a .map has no start: the scenario decides
    elif kind == "crlf":
        return ("\r\n".join(lines) + "\r\n").encode(), "CRLF line ends", False
    elif kind == "swap-rows":
        i, j = rng.randrange(at + 1, len(lines)), rng.randrange(at + 1, len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        refused = False
    elif kind == "type":
        lines[0] = rng.choice(["type tile", "type", "type octile extra"])
        refused = lines[0] != "type tile"
    else:
        lines.insert(rng.randrange(at, len(lines)), "")
    return ("\n".join(lines) + "\n").encode(), f"map: {kind}", refused


def maze_scen(rng: random.Random, text: str, width: int, height: int) -> tuple[FileInput, str, bool]:
    """A mutated .scen (`version 1`, then tab-separated bucket map w h sx sy gx gy optimal)."""
    if rng.random() < 0.2:
        return text_damage(rng, text)
    lines = text.splitlines()
    fields = lines[1].split("\t")
    kind = rng.choice(["field", "fewer", "more", "off-map", "size", "only-version", "spaces", "same",
                       "optimal"])
    refused = True
    if kind == "field":
        index = rng.choice([0, 2, 3, 4, 5, 6, 7])
        value = rng.choice(["abc", "", "1.5", "nan", "-1", "99999999999999999999", "2_0", "\u0663"])
        fields[index] = value
        refused = not (index == 0 and value in ("-1", "99999999999999999999"))  # any int is a bucket
        kind = f"field {index} = {value!r}"
    elif kind == "fewer":
        fields = fields[:-1]
    elif kind == "more":
        fields.append("7")
    elif kind == "off-map":
        fields[rng.choice([4, 5, 6, 7])] = rng.choice([str(width), str(height + 5), "-1"])
    elif kind == "size":
        fields[2] = str(width + 1)
    elif kind == "only-version":
        return b"version 1\n", "scen: no scenarios", True
    elif kind == "spaces":
        return (lines[0] + "\n" + " ".join(fields) + "\n").encode(), "scen: spaces", False
    elif kind == "same":
        fields[6:8] = fields[4:6]
        refused = False  # start = goal: a zero-length walk
    else:
        fields[8] = rng.choice(["nan", "inf", "-1", "abc"])
        refused = fields[8] == "abc"
        kind = f"optimal {fields[8]!r}"
    return (lines[0] + "\n" + "\t".join(fields) + "\n").encode(), f"scen: {kind}", refused


def maze_ascii(rng: random.Random, text: str) -> tuple[FileInput, str, bool]:
    """A mutated ASCII maze (`#` wall, `.` free, `S` start, `G` goal)."""
    if rng.random() < 0.2:
        return text_damage(rng, text)
    rows = text.splitlines()
    kind = rng.choice(["no-start", "two-goals", "wall-in", "char", "short-row", "one-row"])
    refused = True
    if kind == "no-start":
        rows = [r.replace("S", ".") for r in rows]
    elif kind == "two-goals":
        rows[-1] = rows[-1][:-1] + "G" if "G" not in rows[-1][-1:] else rows[-1]
        refused = "".join(rows).count("G") > 1
    elif kind == "wall-in":
        rows = ["#" * len(r) if "G" not in r and "S" not in r else r for r in rows]
        refused = False  # unreachable unless S and G share a row
    elif kind == "char":
        rows[0] = "X" + rows[0][1:]
    elif kind == "short-row":
        rows[-1] = rows[-1][:-1]
        refused = len(rows) > 1
    else:
        rows = rows[:1]
        refused = False
    return ("\n".join(rows) + "\n").encode(), f"ascii: {kind}", refused
