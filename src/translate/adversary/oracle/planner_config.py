"""The adversary's planner: FD search options from `planner=` or `planner-alias=`, with a fallback.

Optimal planning is out of reach on many IPC tasks; when the primary configuration gives up
within its share of the budget, attacks switch to the satisficing fallback and say so.
"""

from __future__ import annotations

import shlex
from dataclasses import dataclass

from ... import fd_install
from ...errors import SpecError
from ..core.spec import Key, text_value

DEFAULT_PLANNER = "astar(lmcut())"
DEFAULT_FALLBACK = "lama-first"

PLANNER_KEYS: tuple[Key, ...] = (
    Key("planner", text_value, None, f"adversary's FD search string (default {DEFAULT_PLANNER})"),
    Key("planner-alias", text_value, None, "adversary's planner as an FD alias, e.g. lama-first"),
    Key("fallback", text_value, DEFAULT_FALLBACK,
        "satisficing planner (alias or search string) used when the planner gives up; 'none' to disable"),
)


@dataclass(frozen=True)
class PlannerConfig:
    """A named list of FD search-component options."""

    name: str
    search_args: tuple[str, ...]
    optimal: bool = False


def from_text(text: str) -> PlannerConfig:
    """An alias name, a bare search string, or full search options (`--evaluator ... --search ...`)."""
    text = text.strip()
    if text.startswith("--"):
        return PlannerConfig(text, tuple(shlex.split(text)), optimal=_looks_optimal(text))
    try:
        return PlannerConfig(text, tuple(fd_install.alias_search_options(text)), optimal=False)
    except KeyError:
        pass
    if "(" not in text:
        raise SpecError(f"unknown FD alias or search string {text!r}")
    return PlannerConfig(text, ("--search", text), optimal=_looks_optimal(text))


def _looks_optimal(text: str) -> bool:
    return text.replace(" ", "").startswith(("astar(", "--searchastar(")) or "--search astar(" in text


def from_options(options: dict) -> tuple[PlannerConfig, PlannerConfig | None]:
    """The (primary, fallback) planners that the SPEC asks for."""
    if options.get("planner") and options.get("planner-alias"):
        raise SpecError("give planner= or planner-alias=, not both")
    primary = from_text(options.get("planner-alias") or options.get("planner") or DEFAULT_PLANNER)
    fallback_text = options.get("fallback") or "none"
    fallback = None if fallback_text == "none" else from_text(fallback_text)
    if fallback is not None and fallback.search_args == primary.search_args:
        fallback = None
    return primary, fallback


def optimal_planner(text: str | None) -> PlannerConfig:
    """The optimal search the exact methods need (default DEFAULT_PLANNER); SpecError otherwise."""
    config = from_text(text or DEFAULT_PLANNER)
    if not config.optimal:
        raise SpecError(f"planner {text!r} is not an optimal search; exact methods need astar(...)")
    return config
