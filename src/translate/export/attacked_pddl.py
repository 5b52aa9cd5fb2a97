"""The attacked task as PDDL, for planners other than Fast Downward.

The domain keeps every action; a removed grounding of a schema is blocked by a fresh predicate:
`negative` mode adds `(not (blocked-SCHEMA ?params))` to the schema's precondition and lists the
removed tuples in `:init` (planners with negative preconditions); `positive` mode adds
`(allowed-SCHEMA ?params)` and lists every grounding the attack kept (STRIPS-only planners).
Removed static facts (unit=fact) are left out of `:init`. For a Stackelberg task the leader's
actions go, so the files are the follower's task after the leader's move.

Groundings FD pruned as unreachable are never applicable, so leaving them out of the positive
mode's allowed tuples changes nothing: either file pair has the attacked SAS task's plans.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from ..errors import OutputError, UnsupportedTask
from . import pddl_text
from .pddl_text import SExpr

MODES = ("negative", "positive")
GUARDS = ("removed", "all")
_MODE_PREFIX = {"negative": "blocked", "positive": "allowed"}


class ExportError(UnsupportedTask):
    """An attack that the PDDL of this domain cannot express exactly."""


@dataclass(frozen=True)
class AttackedTask:
    """What the attack did, in FD's names: `(drive t1 a b)` for operators, `(road a b)` for facts."""

    removed_operators: Sequence[str]
    kept_operators: Sequence[str]
    removed_facts: Sequence[str] = ()
    drop_prefix: str | None = None  # the leader actions of a Stackelberg task (fix_)
    notes: list[str] = field(default_factory=list)


def _fresh(base: str, taken: set[str]) -> str:
    name, suffix = base, 1
    while name in taken:
        name, suffix = f"{base}-{suffix}", suffix + 1
    taken.add(name)
    return name


def _declared_names(domain: list[SExpr]) -> set[str]:
    names = {a[1] for keyword in (":action", ":derived") for a in pddl_text.sections(domain, keyword)
             if len(a) > 1 and isinstance(a[1], str)}
    for keyword in (":predicates", ":functions"):
        names |= {p[0] for s in pddl_text.sections(domain, keyword) for p in s[1:] if isinstance(p, list) and p}
    derived = [d[1][0] for d in pddl_text.sections(domain, ":derived") if len(d) > 1 and isinstance(d[1], list)]
    return names | set(derived)


def _guard_action(action: list[SExpr], guard_atom: list[SExpr], mode: str) -> None:
    """Put the guard first in the action's precondition."""
    guard = ["not", guard_atom] if mode == "negative" else guard_atom
    old = pddl_text.keyword_value(action, ":precondition")
    if old is None or old == []:
        new: SExpr = guard
    elif isinstance(old, list) and old[:1] == ["and"]:
        new = ["and", guard, *old[1:]]
    else:
        new = ["and", guard, old]
    pddl_text.set_keyword_value(action, ":precondition", new, after=":parameters")


def _add_requirement(domain: list[SExpr], requirement: str) -> None:
    requirements = pddl_text.section(domain, ":requirements")
    if requirements is None:
        domain.insert(2, [":requirements", requirement])
    elif requirement not in requirements and ":adl" not in requirements:
        requirements.append(requirement)


def _by_schema(names: Sequence[str]) -> dict[str, list[tuple[str, ...]]]:
    grouped: dict[str, list[tuple[str, ...]]] = {}
    for name in names:
        schema, *args = pddl_text.atom(name)
        grouped.setdefault(schema, []).append(tuple(args))
    return grouped


def check_exact(task: AttackedTask) -> None:
    """FD splits an action with a disjunctive precondition into operators of one name: removing some
    of them, not all, is not a grounding that PDDL can block."""
    shared = set(task.removed_operators) & set(task.kept_operators)
    if shared:
        raise ExportError(f"the attack removed one of several operators FD made of {sorted(shared)[0]} "
                          f"(a disjunctive precondition): PDDL cannot block it alone")


def attacked_pddl(domain_text: str, problem_text: str, task: AttackedTask, mode: str = "negative",
                  guard: str = "removed") -> tuple[str, str]:
    """The attacked domain and problem texts. `guard=all` guards every schema, even those without
    removals, so that every task of a suite shares one domain file."""
    if mode not in MODES or guard not in GUARDS:
        raise ValueError(f"mode {mode!r} / guard {guard!r}")
    check_exact(task)
    domain = pddl_text.parse(domain_text, "domain")
    problem = pddl_text.parse(problem_text, "problem")
    if task.drop_prefix:
        domain[:] = [p for p in domain if not (isinstance(p, list) and p[:1] == [":action"] and len(p) > 1
                                               and isinstance(p[1], str) and p[1].startswith(task.drop_prefix))]
    actions = {a[1]: a for a in pddl_text.sections(domain, ":action") if len(a) > 1 and isinstance(a[1], str)}
    removed, kept = _by_schema(task.removed_operators), _by_schema(task.kept_operators)
    unknown = sorted(set(removed) - set(actions))
    if unknown:
        raise ExportError(f"removed operators of {unknown[0]}, which is no action of the domain")
    guarded = sorted(actions) if guard == "all" else sorted(removed)
    taken = _declared_names(domain)
    predicates = pddl_text.section(domain, ":predicates")
    if predicates is None and guarded:
        predicates = [":predicates"]
        position = next((i for i, p in enumerate(domain) if isinstance(p, list) and p[:1] in
                         ([":action"], [":derived"], [":functions"])), len(domain))
        domain.insert(position, predicates)
    new_init: list[SExpr] = []
    for schema in guarded:
        action = actions[schema]
        parameters = pddl_text.keyword_value(action, ":parameters") or []
        if not isinstance(parameters, list):
            raise ExportError(f"action {schema}: cannot read its :parameters")
        arity = len(pddl_text.variables(parameters))
        for args in removed.get(schema, []) + kept.get(schema, []):
            if len(args) != arity:
                raise ExportError(f"operator ({' '.join((schema, *args))}) does not match action {schema}'s "
                                  f"{arity} parameters")
        name = _fresh(f"{_MODE_PREFIX[mode]}-{schema}", taken)
        predicates.append([name, *parameters])
        _guard_action(action, [name, *pddl_text.variables(parameters)], mode)
        tuples = removed.get(schema, []) if mode == "negative" else kept.get(schema, [])
        new_init += [[name, *args] for args in sorted(set(tuples))]
    if mode == "negative" and guarded:
        _add_requirement(domain, ":negative-preconditions")
    init = pddl_text.section(problem, ":init")
    if init is None:
        raise ExportError("the problem has no :init")
    facts = [list(pddl_text.atom(f)) for f in task.removed_facts]
    missing = [f for f, atom in zip(task.removed_facts, facts) if atom not in init[1:]]
    if missing:
        raise ExportError(f"removed fact {missing[0]} is not in the problem's :init")
    init[1:] = [f for f in init[1:] if f not in facts] + new_init
    return pddl_text.write(domain), pddl_text.write(problem)


def attacked_task(report: dict, kept_operators: Sequence[str]) -> AttackedTask:
    """What an attack report says was removed, with the operators the attacked SAS task still has."""
    from ..adversary.stackelberg import LEADER_PREFIX

    facts = [fact for unit in report.get("units", []) for fact in unit.get("facts", [])]
    leader = LEADER_PREFIX if report.get("unit") == "stackelberg" else None
    return AttackedTask(list(report["removed"]), list(kept_operators), facts, leader)


def attacked_pddl_files(directory: Path, report: dict, kept_operators: Sequence[str], domain_file: str,
                        problem_file: str, mode: str) -> dict[Path, str]:
    """DIR/domain.pddl and DIR/problem.pddl of the attacked task (texts, to be written with the other outputs)."""
    try:
        texts = [Path(name).read_text(encoding="utf-8", errors="replace") for name in (domain_file, problem_file)]
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"cannot write the attacked PDDL: {error}") from None
    domain, problem = attacked_pddl(*texts, attacked_task(report, kept_operators), mode)
    return {directory / "domain.pddl": domain, directory / "problem.pddl": problem}
