"""Static facts of the PDDL initial state as removal units (`unit=fact`, `facts` in units files).

FD's translator compiles static facts away (the SAS task has no variable for `(connected a b)`), so
they are read from the PDDL files again: a predicate is static when no action schema adds or deletes
it and no `:derived` rule defines it. A grounded operator *needs* a static fact when the fact is a
positive atom of its schema's top-level precondition conjunction, instantiated with the operator's
arguments. Static atoms under `or`, `not`, `imply`, quantifiers or effect conditions do not count:
deleting such a fact would not simply remove the operator (it could keep it, split it or enable
it), so the conservative reading is that the operator does not need the fact.
"""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from fast_downward.translate import pddl, pddl_parser

from ..errors import SpecError, TranslateError
from .core.removal import Unit
from .core.surface import Pattern, admitted, parse_patterns, split_name

PddlFiles = tuple[str | Path, str | Path]  # the domain and problem files
FACT_NOUN = "static fact of the initial state"


@dataclass(frozen=True)
class StaticFacts:
    """The static init facts of a task, which operators need each, and why other predicates are not static."""

    facts: list[str]  # "(connected a b)", in the order of the problem's :init
    needs: dict[str, frozenset[int]]  # fact -> indices of the SAS operators that need it
    changed_by: dict[str, str]  # fluent predicate -> an action schema that changes it
    derived: frozenset[str]
    static: frozenset[str]  # static predicates of the domain (with or without facts)

    def units(self) -> list[Unit]:
        """One unit of cost 1 per static fact that some operator needs (the others change nothing), those
        that remove fewer operators first: methods that take the first of equally cheap units containing
        an operator (list, window) then delete `(connected a b)` for `(drive t1 a b)`, not `(truck t1)`."""
        needed = [fact for fact in self.facts if self.needs.get(fact)]
        return [Unit(fact, self.needs[fact], 1, (fact,)) for fact in sorted(needed, key=lambda f: len(self.needs[f]))]

    def matching(self, text: str) -> list[str]:
        """The facts the patterns admit; SpecError (one line) for a fluent, derived or unknown
        predicate, or a pattern that matches no static fact."""
        patterns = parse_patterns(text)
        for predicate, args in patterns:
            self._check_predicate(f"({' '.join((predicate, *args))})", predicate)
        return [self.facts[i] for i in admitted(patterns, self.facts, FACT_NOUN)]

    def _check_predicate(self, written: str, predicate: str) -> None:
        if predicate in self.changed_by:
            raise SpecError(f"{written} is not a static fact: action {self.changed_by[predicate]} changes "
                            f"{predicate}")
        if predicate in self.derived:
            raise SpecError(f"{written} is not a static fact: {predicate} is a derived predicate")
        if predicate not in self.static:
            raise SpecError(f"{written} names {predicate!r}, which is no predicate of the domain; "
                            f"static predicates: {', '.join(sorted(self.static)) or 'none'}")


def _atom_text(predicate: str, args: Sequence[str]) -> str:
    return f"({' '.join((predicate, *args))})"


def _top_level_atoms(condition: object) -> list[pddl.Atom]:
    """Positive atoms of the top-level conjunction (nested conjunctions flattened)."""
    if isinstance(condition, pddl.Atom):
        return [condition]
    if isinstance(condition, pddl.Conjunction):
        return [atom for part in condition.parts for atom in _top_level_atoms(part)]
    return []


def _parse(files: PddlFiles) -> pddl.Task:
    domain, problem = files
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # the parser prints warnings
            return pddl_parser.open(domain_filename=str(domain), problem_filename=str(problem))
    except (SystemExit, Exception) as error:  # translated once already: only if a file changed since
        raise TranslateError(f"cannot read the static facts of {problem}: {' '.join(str(error).split())}") from None


def read_static_facts(files: PddlFiles, operator_names: Sequence[str]) -> StaticFacts:
    """Parse the PDDL task and work out, per static init fact, the SAS operators that need it."""
    task = _parse(files)
    derived = frozenset(axiom.name for axiom in task.axioms)
    changed_by: dict[str, str] = {}
    for action in task.actions:
        for effect in action.effects:
            changed_by.setdefault(effect.literal.predicate, action.name)
    static = frozenset(p.name for p in task.predicates
                       if p.name != "=" and p.name not in derived and p.name not in changed_by)
    facts = list(dict.fromkeys(_atom_text(atom.predicate, atom.args) for atom in task.init
                               if isinstance(atom, pddl.Atom) and atom.predicate in static))
    known = set(facts)
    schemas = {action.name: action for action in task.actions}
    needed: dict[str, set[int]] = {}
    for index, name in enumerate(operator_names):
        schema, args = split_name(name)
        action = schemas.get(schema)
        if action is None or len(args) != action.num_external_parameters:
            continue  # not an instance of a PDDL schema (cannot happen for translated tasks)
        binding = {p.name: arg for p, arg in zip(action.parameters, args)}
        for atom in _top_level_atoms(action.precondition):
            if atom.predicate in static:
                fact = _atom_text(atom.predicate, [binding.get(a, a) for a in atom.args])
                if fact in known:
                    needed.setdefault(fact, set()).add(index)
    return StaticFacts(facts, {f: frozenset(ops) for f, ops in needed.items()}, changed_by, derived, static)
