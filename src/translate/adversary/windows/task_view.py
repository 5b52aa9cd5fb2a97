"""The adversary's view of a SAS task: states, applicable operators, successors, atoms, goal test.

A state is a tuple of variable values. Operators are compiled once into flat precondition and
effect lists, and indexed by one precondition each, so that finding the applicable operators of
a state only checks the operators whose indexed fact holds (plus the few without preconditions).
Derived variables (axioms) are evaluated after each step, layer by layer, to a fixpoint.
"""

from __future__ import annotations

import re
from typing import Iterator, Sequence

from fast_downward.translate.sas_tasks import SASTask

from ..core.operators import compile_operators

State = tuple[int, ...]
Atom = tuple[str, tuple[str, ...]]  # (predicate, arguments)

_ATOM = re.compile(r"^Atom ([^(]+)\((.*)\)$")


def parse_atom(value_name: str) -> Atom | None:
    """`Atom at(c1, sfo)` -> ("at", ("c1", "sfo")); negated atoms and `<none of those>` -> None."""
    match = _ATOM.match(value_name)
    if match is None:
        return None
    args = tuple(arg.strip() for arg in match.group(2).split(",")) if match.group(2).strip() else ()
    return match.group(1).strip(), args


def operator_schema(name: str) -> tuple[str, tuple[str, ...]]:
    """`(unload c5 p2 phx)` -> ("unload", ("c5", "p2", "phx"))."""
    tokens = name.strip().strip("()").split()
    return (tokens[0].lower() if tokens else ""), tuple(tokens[1:])


class TaskView:
    """States and transitions of a SAS task, with operators that can be switched off."""

    def __init__(self, task: SASTask) -> None:
        self.task = task
        variables = task.variables
        self.ranges = list(variables.ranges)
        self.operators = compile_operators(task)
        self.names = [op.name for op in task.operators]
        self.schemas = [operator_schema(name) for name in self.names]
        self.atoms: list[list[Atom | None]] = [[parse_atom(name) for name in names]
                                               for names in variables.value_names]
        self.goal = tuple(task.goal.pairs)
        self.alive = [True] * len(self.operators)
        self._derived = [var for var, layer in enumerate(variables.axiom_layers) if layer >= 0]
        self._axiom_layers = self._group_axioms(task)
        self._defaults = {var: task.init.values[var] for var in self._derived}
        self._build_index()
        self.init: State = self.evaluate_axioms(list(task.init.values))

    # --- applicable operators -------------------------------------------------------------
    def _build_index(self) -> None:
        """Index each operator under its precondition on the variable with the largest domain."""
        self._by_fact: list[list[list[int]]] = [[[] for _ in range(size)] for size in self.ranges]
        self._unconditioned: list[int] = []
        for index, op in enumerate(self.operators):
            if not op.pre:
                self._unconditioned.append(index)
                continue
            var, value = max(op.pre, key=lambda fact: self.ranges[fact[0]])
            self._by_fact[var][value].append(index)
        self._checks = [op.pre for op in self.operators]

    def applicable(self, state: Sequence[int]) -> Iterator[int]:
        """Indices of the live operators applicable in `state`."""
        alive, checks = self.alive, self._checks
        for index in self._unconditioned:
            if alive[index]:
                yield index
        for var, value in enumerate(state):
            for index in self._by_fact[var][value]:
                if alive[index]:
                    for pvar, pval in checks[index]:
                        if state[pvar] != pval:
                            break
                    else:
                        yield index

    def remove(self, index: int) -> None:
        """Switch an operator off: it is never applicable again."""
        self.alive[index] = False

    # --- transitions ----------------------------------------------------------------------
    def successor(self, state: Sequence[int], index: int) -> State:
        op = self.operators[index]
        values = list(state)
        for conditions, var, after in op.conditional:
            if all(state[cvar] == cval for cvar, cval in conditions):
                values[var] = after
        for var, after in op.effects:
            values[var] = after
        if self._derived:
            return self.evaluate_axioms(values)
        return tuple(values)

    def cost(self, index: int) -> int:
        return self.operators[index].cost

    def is_goal(self, state: Sequence[int]) -> bool:
        return all(state[var] == value for var, value in self.goal)

    def goal_count(self, state: Sequence[int]) -> int:
        return sum(1 for var, value in self.goal if state[var] != value)

    # --- atoms ----------------------------------------------------------------------------
    def true_atoms(self, state: Sequence[int]) -> set[Atom]:
        """The positive atoms true in `state`."""
        atoms = self.atoms
        return {atom for var, value in enumerate(state) if (atom := atoms[var][value]) is not None}

    def atom(self, var: int, value: int) -> Atom | None:
        return self.atoms[var][value]

    # --- axioms ---------------------------------------------------------------------------
    @property
    def axiom_rules(self) -> list[tuple[tuple[tuple[int, int], ...], int, int]]:
        """Every axiom as (conditions, derived variable, value), all layers."""
        return [rule for layer in self._axiom_layers for rule in layer]

    @property
    def derived_defaults(self) -> dict[int, int]:
        """Derived variable -> its default value (what holds unless an axiom fires)."""
        return dict(self._defaults)

    @staticmethod
    def _group_axioms(task: SASTask) -> list[list[tuple[tuple[tuple[int, int], ...], int, int]]]:
        layers: dict[int, list] = {}
        for axiom in task.axioms:
            var, value = axiom.effect
            layer = task.variables.axiom_layers[var]
            layers.setdefault(layer, []).append((tuple(axiom.condition), var, value))
        return [layers[layer] for layer in sorted(layers)]

    def evaluate_axioms(self, values: list[int]) -> State:
        """Reset derived variables to their defaults, then apply each axiom layer to a fixpoint."""
        if not self._derived:
            return tuple(values)
        for var, default in self._defaults.items():
            values[var] = default
        for layer in self._axiom_layers:
            changed = True
            while changed:
                changed = False
                for conditions, var, value in layer:
                    if values[var] != value and all(values[c] == v for c, v in conditions):
                        values[var] = value
                        changed = True
        return tuple(values)
