"""Planner configurations of the planner-robustness grid: FD configurations (run by FD's own driver, the
installed one, never attacked) and external planners given as shell command templates.

An entry (``;``-separated in ``ADV_EXP_PLANNERS``) is one of

- a known name: an agent of ``grid_settings.AGENTS`` (``lama-first``, ``lazy-greedy-ff``, ``optimal``,
  ``ffcea``) or ``pyperplan`` (PyPI ``pyperplan``: greedy best-first search with h^FF);
- an FD alias (``lama-first``) or FD component options: a search string (``astar(lmcut())``) or options that
  start with ``--`` (``--evaluator h=ff() --search lazy_greedy([h])``), each checked by FD's search before any
  run is built;
- ``NAME=CONFIG`` for any of the above under a name of one's own, or ``NAME=TEMPLATE``: a shell command with
  ``{domain}``, ``{problem}`` and ``{plan}`` (the file it must write its plan to).

Entries are separated by ``;``, so a template chains commands with ``&&``. An external planner runs through
``run_external.py`` (its stderr joined to its stdout, its CPU time measured); its run is solved when the plan
file exists.
"""

from __future__ import annotations

import importlib.util
import re
import shlex
import sys
from dataclasses import dataclass, replace

import grid_settings

#: The plan file of every run: FD's default name, the one the validator (validate_plan.find_plan) reads.
PLAN_FILE = "sas_plan"
PLACEHOLDERS = ("domain", "problem", "plan")
#: lab stops an external planner this much (wall clock) after its CPU time limit.
WALL_SLACK_S = 30
DEFAULT_PLANNERS = ["lama-first", "lazy-greedy-ff", "astar(lmcut())"]
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_.+-]*")


@dataclass(frozen=True)
class Planner:
    """One planner configuration: FD (driver and component options) or external (a template)."""

    name: str
    kind: str  # "fd" or "external"
    driver_options: tuple[str, ...] = ()
    component_options: tuple[str, ...] = ()
    template: str = ""
    #: external: a regular expression over its log that means it proved the task unsolvable
    unsolvable_pattern: str | None = None

    def shell_command(self) -> str:
        """The template for lab: ``{domain}`` and ``{problem}`` left for lab to fill, ``{plan}`` the plan file,
        every other brace kept (lab formats each argument with ``str.format``)."""
        escaped = self.template.replace("{", "{{").replace("}", "}}")
        for name in PLACEHOLDERS:
            escaped = escaped.replace("{{" + name + "}}", PLAN_FILE if name == "plan" else "{" + name + "}")
        return escaped

    def properties(self) -> dict:
        """What a run records of its planner (lab's info table reads driver_options and component_options)."""
        if self.kind == "fd":
            return {"planner_kind": "fd", "driver_options": list(self.driver_options),
                    "component_options": list(self.component_options)}
        return {"planner_kind": "external", "planner_template": self.template,
                "unsolvable_pattern": self.unsolvable_pattern}


def pyperplan() -> Planner:
    """pyperplan's greedy best-first search with h^FF; it writes PROBLEM.soln, moved to the plan file. It
    says "No solution could be found" when the search space is exhausted (gbf prunes only h^FF = infinity,
    so that is a proof). It reads STRIPS with types only: no action costs, no negative preconditions
    (robustness suites for it need ``--spec pddl=positive``)."""
    if importlib.util.find_spec("pyperplan") is None:
        raise ValueError("pyperplan is not installed (pip install pyperplan==2.1)")
    template = (f"{shlex.quote(sys.executable)} -m pyperplan -s gbf -H hff {{domain}} {{problem}} "
                "&& if [ -f {problem}.soln ]; then mv {problem}.soln {plan}; fi")
    return Planner("pyperplan", "external", template=template, unsolvable_pattern=r"No solution could be found")


def _fd(name: str, driver_options: list[str], component_options: list[str]) -> Planner:
    from adversarial_translate.adversary.oracle.planner_check import rejection
    from adversarial_translate.fd_install import alias_search_options

    for position, option in enumerate(driver_options):
        if option == "--alias":
            alias = driver_options[position + 1] if position + 1 < len(driver_options) else ""
            try:
                alias_search_options(alias)
            except KeyError:
                raise ValueError(f"{name}: FD has no alias {alias!r}") from None
    if component_options:
        reason = rejection(tuple(component_options))
        if reason is not None:
            raise ValueError(f"{name}: FD rejects {' '.join(component_options)!r}: {reason}")
    return Planner(name, "fd", tuple(driver_options), tuple(component_options))


def _split_alias(options: list[str]) -> tuple[list[str], list[str]]:
    """``--alias NAME`` is an option of FD's driver, the rest go to its search component."""
    driver: list[str] = []
    while "--alias" in options:
        position = options.index("--alias")
        driver += options[position:position + 2]
        del options[position:position + 2]
    return driver, options


def _slug(text: str) -> str:
    """A name for a search string: ``astar(lmcut())`` -> ``astar-lmcut``."""
    return re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-").lower() or "planner"


def parse_planner(text: str) -> Planner:
    """One entry (see the module's docstring); a ValueError names what is wrong."""
    from adversarial_translate.fd_install import driver_module

    text = text.strip()
    name, config = None, text
    head, sep, tail = text.partition("=")
    if sep and _NAME.fullmatch(head.strip()):
        name, config = head.strip(), tail.strip()
    if not config:
        raise ValueError(f"planner {text!r} has no configuration")
    if "{problem}" in config or "{plan}" in config or "{domain}" in config:
        missing = [p for p in PLACEHOLDERS if "{" + p + "}" not in config]
        if missing:
            raise ValueError(f"planner template {config!r} lacks {', '.join('{' + p + '}' for p in missing)}")
        if name is None:
            raise ValueError(f"an external planner needs a name: NAME={config}")
        return Planner(name, "external", template=config)
    if config == "pyperplan":
        planner = pyperplan()
        return planner if name is None else replace(planner, name=name)
    if config in grid_settings.AGENTS:
        driver_options, component_options = grid_settings.AGENTS[config]
        return _fd(name or config, list(driver_options), list(component_options))
    if config in driver_module("aliases").ALIASES:
        return _fd(name or config, ["--alias", config], [])
    if config.startswith("--"):
        return _fd(name or _slug(config), *_split_alias(shlex.split(config)))
    if "(" in config:
        return _fd(name or _slug(config), [], ["--search", config])
    raise ValueError(f"planner {text!r} is not a known name ({', '.join(sorted(grid_settings.AGENTS))}, "
                     "pyperplan), an FD alias, a search string or a template with {domain} {problem} {plan}")


def parse_planners(texts: list[str]) -> list[Planner]:
    """Each entry a planner of the grid; two of one name is an error."""
    planners = [parse_planner(text) for text in texts]
    if not planners:
        raise ValueError("no planner given")
    names = [p.name for p in planners]
    twice = next((n for i, n in enumerate(names) if n in names[:i]), None)
    if twice is not None:
        raise ValueError(f"two planners are named {twice!r}: give one a name, NAME=CONFIG")
    return planners
