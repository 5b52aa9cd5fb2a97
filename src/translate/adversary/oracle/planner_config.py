"""The adversary's planner: FD search options from `planner=` or `planner-alias=`, with a fallback.

Optimal planning is out of reach on many IPC tasks; when the primary configuration gives up
within its share of the budget, attacks switch to the satisficing fallback and say so.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass

from ... import fd_install
from ...errors import SpecError
from ..core.splitting import split_top_level
from . import planner_check, symbolic
from ..core.spec import Key, text_value

DEFAULT_PLANNER = "astar(lmcut())"
DEFAULT_FALLBACK = "lama-first"
# `planner=auto` for the exact methods: these race on the first question (oracle/portfolio.py).
AUTO = "auto"
OPTIMAL_PORTFOLIO = ("astar(lmcut())", "astar(ipdb())", "astar(blind())")
SYMBOLIC = f"{symbolic.SEARCH_NAME}()"  # our BDD search (oracle/symbolic), in the portfolio where dd is installed

def planner_value(text: str) -> str:
    """A SPEC planner value FD accepts (checked when the SPEC is read, before anything runs)."""
    from_text(text_value(text))
    return text


def fallback_value(text: str) -> str:
    return text if text == "none" else planner_value(text)


def optimal_planner_value(text: str) -> str:
    optimal_planner(text_value(text))
    return text


PLANNER_KEYS: tuple[Key, ...] = (
    Key("planner", planner_value, None, f"adversary's FD search string (default {DEFAULT_PLANNER})"),
    Key("planner-alias", planner_value, None, "adversary's planner as an FD alias, e.g. lama-first"),
    Key("fallback", fallback_value, DEFAULT_FALLBACK,
        "satisficing planner (alias or search string) used when the planner gives up; 'none' to disable"),
)


@dataclass(frozen=True)
class PlannerConfig:
    """A named list of FD search-component options."""

    name: str
    search_args: tuple[str, ...]
    optimal: bool = False
    portfolio: tuple["PlannerConfig", ...] = ()  # auto: the configurations to race, this one first
    command: tuple[str, ...] = ()  # the program to run instead of FD's search binary (symbolic)
    # it reads the whole task and `--removed I,J,... --layers DIR` (symbolic: the whole task's goal distances,
    # computed by the first call into DIR, guide every later one)
    whole_task: bool = False


def from_text(text: str, check: bool = True) -> PlannerConfig:
    """An alias name, a bare search string, or full search options (`--evaluator ... --search ...`).

    With `check`, FD's search binary is asked whether it accepts the options (SpecError if not).
    `symbolic()` is our own BDD search, not FD's."""
    text = text.strip()
    if text.startswith(f"{symbolic.SEARCH_NAME}("):
        return _symbolic(text)
    if text.startswith("--"):
        args = tuple(shlex.split(text))
    else:
        try:
            args = tuple(fd_install.alias_search_options(text))
        except KeyError:
            if "(" not in text:
                raise SpecError(f"unknown FD alias or search string {text!r}") from None
            args = ("--search", text)
    if check:
        reason = planner_check.rejection(args)
        if reason is not None:
            raise SpecError(f"FD rejects the planner {text!r}: {reason}")
    return PlannerConfig(text, args, optimal=is_optimal(args))


def _symbolic(text: str) -> PlannerConfig:
    if text != SYMBOLIC:
        raise SpecError(f"planner {text!r}: {SYMBOLIC} takes no options")
    if not symbolic.available():
        raise SpecError(f"planner {SYMBOLIC} needs the dd package with CUDD (pip install dd; wheels for "
                        "CPython >= 3.11)")
    return PlannerConfig(SYMBOLIC, ("--search", SYMBOLIC), optimal=True, command=symbolic.command(),
                         whole_task=True)


def with_search_option(search_args: tuple[str, ...], option: str) -> tuple[str, ...]:
    """`search_args` with `option` (`bound=B`, `max_time=T`) added to the search algorithm's call of the last
    `--search` (inside any `let` bindings): FD's search algorithms all take both."""
    args = list(search_args)
    index = len(args) - 1 - args[::-1].index("--search")
    args[index + 1] = _with_option(args[index + 1].strip(), option, depth=0)
    return tuple(args)


def _with_option(config: str, option: str, depth: int) -> str:
    """`option` in the search call of `config`, inside FD's `let(name, definition, body)` bindings (FD 26's
    aliases: lama-first is a let of h^lm around a let of h^FF around lazy_greedy)."""
    call = _CALL.match(config)
    if call is None or not config.endswith(")") or depth > 20:
        raise ValueError(f"cannot add {option} to search {config!r}")
    inner = config[call.end():-1]
    if call.group(1) == "let":
        parts = split_top_level(inner)
        body = _with_option(parts[-1].strip(), option, depth + 1)
        return f"{config[:call.end()]}{','.join(parts[:-1])}, {body})"
    return f"{config[:-1]}{'' if not inner.strip() else ', '}{option})"


def time_capped(planner: PlannerConfig, seconds: float) -> PlannerConfig | None:
    """`planner` whose search stops itself after `seconds` of searching (FD's max_time, exit code
    SEARCH_UNSOLVED_INCOMPLETE), where a sub-second wall-clock cap would cost FD's kill grace and
    RLIMIT_CPU's whole seconds; None for our own symbolic search or a search FD will not cap."""
    if planner.command or "--search" not in planner.search_args:
        return None
    try:
        probe = with_search_option(planner.search_args, "max_time=1")
    except ValueError:
        return None
    if planner_check.rejection(probe) is not None:  # asked once per planner (cached)
        return None
    return PlannerConfig(f"{planner.name} (max_time={seconds:g})",
                         with_search_option(planner.search_args, f"max_time={seconds:g}"), planner.optimal)


def portfolio_searches() -> tuple[str, ...]:
    """What planner=auto races: FD's A* searches, and the symbolic search where it can run."""
    symbolic_search = (SYMBOLIC,) if symbolic.available() else ()
    # blind last: of the race's candidates started together, the last listed stops first when they hold too
    # much memory together (portfolio.py), and blind is the one least likely to answer by then
    return OPTIMAL_PORTFOLIO[:2] + symbolic_search + OPTIMAL_PORTFOLIO[2:]


# Evaluators whose estimates never exceed the optimal cost: A* with one of them is optimal.
ADMISSIBLE = frozenset({"blind", "lmcut", "hmax", "hm", "ipdb", "pdb", "cpdbs", "zopdbs", "gapdb", "cegar",
                        "merge_and_shrink", "operatorcounting", "diverse_potentials", "initial_state_potential",
                        "all_states_potential", "sample_based_potentials", "landmark_cost_partitioning",
                        "max"})
_CALL = re.compile(r"\s*([A-Za-z_]\w*)\s*\(")


def is_optimal(search_args: tuple[str, ...]) -> bool:
    """Is this `astar(h)` with an admissible h (or a max over admissible ones)? Unknown forms: no."""
    definitions: dict[str, str] = {}
    search = None
    for position, arg in enumerate(search_args[:-1]):
        if arg in ("--evaluator", "--heuristic"):
            name, _, expression = search_args[position + 1].partition("=")
            definitions[name.strip()] = expression.strip()
        elif arg == "--search":
            search = search_args[position + 1]
    call = _CALL.match(search or "")
    if search is None or call is None or call.group(1) != "astar":
        return False
    argument = split_top_level(search[call.end():].rstrip().removesuffix(")"))[0].strip()
    return _admissible(argument, definitions, depth=0)


def _admissible(expression: str, definitions: dict[str, str], depth: int) -> bool:
    if depth > 5:
        return False
    if expression in definitions:
        return _admissible(definitions[expression], definitions, depth + 1)
    call = _CALL.match(expression)
    if call is None or call.group(1) not in ADMISSIBLE:
        return False
    if call.group(1) != "max":
        return True
    inner = expression[call.end():].strip().removesuffix(")").strip().removeprefix("[").removesuffix("]")
    return all(_admissible(part.strip(), definitions, depth + 1) for part in split_top_level(inner) if part.strip())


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
    """The optimal search the exact methods need (default auto: a portfolio); SpecError otherwise."""
    if (text or AUTO).strip() == AUTO:
        # our own strings, FD 26.06's syntax (test_portfolio asks FD about each): not asked again on every run,
        # which cost three FD starts, ~50 ms of a 0.5 s frontier on a small Stackelberg task
        configs = tuple(from_text(search, check=False) for search in portfolio_searches())
        return PlannerConfig(configs[0].name, configs[0].search_args, True, configs)
    config = from_text(text)
    if not config.optimal:
        raise SpecError(f"planner {text!r} is not an optimal search; exact methods need A* with an "
                        f"admissible heuristic ({', '.join(sorted(ADMISSIBLE - {'max'}))}, or a max of them)")
    return config
