"""Threat model `agent-heuristic`: read the agent's search and heuristic from its FD options.

The agent's options are the `--search` (and `--evaluator`) strings FD gets, e.g.
`--evaluator hff=ff() --search "lazy_greedy([hff, hcea], preferred=[hff, hcea])"`. The first
evaluator of the search call, resolved through `--evaluator` and `let(...)` names, gives the
heuristic; the search call gives the algorithm. Only what our adversary implements is used.
"""

from __future__ import annotations

import re

from ..core.splitting import split_top_level
from .search_heuristics import HEURISTICS

_CALL = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*(\(|$|,|\]|\))")
_LET = re.compile(r"^\s*let\(\s*([A-Za-z_]\w*)\s*,(.*)\)\s*$", re.S)
# FD's heuristic plugin names for the ones we implement
FD_HEURISTICS = {"ff": "ff", "add": "add", "goalcount": "goalcount", "blind": "blind"}


def _algorithm(name: str) -> str | None:
    if name == "astar":
        return "astar"
    if "greedy" in name or "wastar" in name or name in ("ehc", "eager", "lazy"):
        return "gbfs"
    return None


def agent_model(agent_search: list[str]) -> tuple[str, str] | tuple[None, str]:
    """(algorithm, heuristic) of the agent, or (None, why not) when we cannot mirror it."""
    definitions: dict[str, str] = {}
    search = None
    for position, arg in enumerate(agent_search):
        if arg in ("--evaluator", "--heuristic") and position + 1 < len(agent_search):
            name, _, expression = agent_search[position + 1].partition("=")
            definitions[name.strip()] = expression.strip()
        if arg == "--search" and position + 1 < len(agent_search):
            search = agent_search[position + 1]
    if search is None:
        return None, "no --search in the agent's options"
    while (let := _LET.match(search)):  # let(name, definition, body)
        name, rest = let.group(1), let.group(2)
        parts = split_top_level(rest)
        definitions[name] = parts[0].strip()
        search = ",".join(parts[1:])
    call = _CALL.match(search)
    if call is None or call.group(2) != "(":
        return None, f"cannot read the agent's search {search!r}"
    algorithm = _algorithm(call.group(1))
    if algorithm is None:
        return None, f"agent search {call.group(1)} is not one the adversary mirrors"
    inner = search[call.end():]
    first = split_top_level(inner.lstrip("[ "))[0]
    token = _CALL.match(first)
    if token is None:
        return None, f"cannot read the agent's heuristic in {search!r}"
    name = token.group(1)
    for _ in range(5):  # follow evaluator names
        if name not in definitions:
            break
        resolved = _CALL.match(definitions[name])
        if resolved is None:
            break
        name = resolved.group(1)
    heuristic = FD_HEURISTICS.get(name)
    if heuristic is None or heuristic not in HEURISTICS:
        return None, f"agent heuristic {name} is not implemented by the adversary"
    return algorithm, heuristic
