"""Windows: n states joined by n-1 grounded operators, normalized and put in canonical form.

Normalization drops the atoms true in all n states (they say nothing about what the window
does). Two windows are equivalent when a bijection of object names maps one onto the other and
the operator schemas agree in order; domain constants keep their names. Equivalence is decided
by a canonical form: objects are renamed ?0, ?1, ... by a canonical labeling that does not look
at names. Colour refinement over the window's atoms and operator arguments orders the objects
by their role; ties left after refinement are broken by trying each candidate in turn
(individualization) and keeping the smallest encoding, so any renaming of a window, and any
order of its atoms, gives the same form. Windows are small, so that search stays cheap; a cap on
its leaves guards against pathological symmetry (then the form is deterministic but a few
equivalent windows may be missed).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Iterable, Sequence

from .task_view import Atom, State, TaskView

DEFAULT_WINDOW = 4
LEAF_LIMIT = 720

Operator = tuple[str, tuple[str, ...]]  # (schema, arguments)
Encoding = tuple[tuple[tuple[str, tuple[str, ...]], ...], tuple[tuple[tuple[str, tuple[str, ...]], ...], ...]]


@dataclass(frozen=True)
class Window:
    """Normalized states (sets of atoms) and the operators between them, with real names."""

    states: tuple[frozenset[Atom], ...]
    ops: tuple[Operator, ...]

    def __post_init__(self) -> None:
        if len(self.states) != len(self.ops) + 1:
            raise ValueError("a window has one state more than operators")

    @property
    def schemas(self) -> tuple[str, ...]:
        return tuple(schema for schema, _ in self.ops)

    def as_json(self) -> dict:
        return {"ops": [f"({schema} {' '.join(args)})".replace(" )", ")") for schema, args in self.ops],
                "states": [sorted(_atom_text(atom) for atom in state) for state in self.states]}


def _atom_text(atom: Atom) -> str:
    return f"{atom[0]}({', '.join(atom[1])})"


def normalize(states: Sequence[Iterable[Atom]], ops: Sequence[Operator]) -> Window:
    """The window with the atoms common to all states removed."""
    sets = [frozenset(state) for state in states]
    common = frozenset.intersection(*sets) if sets else frozenset()
    return Window(tuple(state - common for state in sets), tuple(ops))


def window_from_trace(view: TaskView, states: Sequence[State], ops: Sequence[int]) -> Window:
    """The normalized window of consecutive states (as SAS value tuples) and operator indices.

    Only variables whose value differs somewhere in the window contribute atoms: an atom lives
    in exactly one variable, so an unchanged variable gives an atom common to all states."""
    first = states[0]
    changing = [var for var in range(len(first)) if any(state[var] != first[var] for state in states[1:])]
    atoms = view.atoms
    normalized = []
    for state in states:
        normalized.append(frozenset(atom for var in changing if (atom := atoms[var][state[var]]) is not None))
    common = frozenset.intersection(*normalized)
    return Window(tuple(state - common for state in normalized), tuple(view.schemas[op] for op in ops))


# --- canonical form -----------------------------------------------------------------------------

class _Structure:
    """The window as items (atoms per state, operators) whose arguments are object slots."""

    def __init__(self, window: Window, constants: frozenset[str]) -> None:
        self.window = window
        self.constants = constants
        items: list[tuple[tuple, tuple[str, ...]]] = []
        for position, (schema, args) in enumerate(window.ops):
            items.append((("a", position, schema, len(args)), args))
        for position, state in enumerate(window.states):
            for predicate, args in state:
                items.append((("s", position, predicate, len(args)), args))
        self.items = items
        self.objects = sorted({arg for _, args in items for arg in args if arg not in constants})
        self.occurrences: dict[str, list[tuple[int, int]]] = {obj: [] for obj in self.objects}
        for item_index, (_, args) in enumerate(items):
            for slot, arg in enumerate(args):
                if arg not in constants:
                    self.occurrences[arg].append((item_index, slot))

    def _term(self, arg: str, colours: dict[str, int]) -> tuple[str, object]:
        return ("c", arg) if arg in self.constants else ("o", colours[arg])

    def refine(self, colours: dict[str, int]) -> dict[str, int]:
        """Colour refinement to a fixpoint; a colour is the number of objects with a smaller
        signature, so cells keep their place and individualizing one member never collides."""
        cells = len(set(colours.values()))
        while True:
            signatures = {}
            for obj in self.objects:
                context = []
                for item_index, slot in self.occurrences[obj]:
                    descriptor, args = self.items[item_index]
                    context.append((descriptor, slot, tuple(self._term(a, colours) for a in args)))
                context.sort()
                signatures[obj] = (colours[obj], tuple(context))
            ordered = sorted(signatures.values())
            start: dict = {}
            for position, signature in enumerate(ordered):
                start.setdefault(signature, position)
            colours = {obj: start[signatures[obj]] for obj in self.objects}
            new_cells = len(start)
            if new_cells == cells:
                return colours
            cells = new_cells

    def encode(self, colours: dict[str, int]) -> Encoding:
        def rename(arg: str) -> str:
            return arg if arg in self.constants else f"?{colours[arg]}"
        ops = tuple((schema, tuple(map(rename, args))) for schema, args in self.window.ops)
        states = tuple(tuple(sorted((p, tuple(map(rename, args))) for p, args in state))
                       for state in self.window.states)
        return ops, states


def canonical_encoding(window: Window, constants: frozenset[str] = frozenset()) -> Encoding:
    """The smallest encoding over all canonical labelings of the window's objects."""
    structure = _Structure(window, constants)
    best: list[Encoding] = []
    leaves = [0]

    def search(colours: dict[str, int]) -> None:
        colours = structure.refine(colours)
        sizes: dict[int, list[str]] = {}
        for obj, colour in colours.items():
            sizes.setdefault(colour, []).append(obj)
        ties = [colour for colour, members in sizes.items() if len(members) > 1]
        if not ties:
            leaves[0] += 1
            encoding = structure.encode(colours)
            if not best or encoding < best[0]:
                best[:] = [encoding]
            return
        cell = min(ties)
        for member in sizes[cell]:
            if leaves[0] >= LEAF_LIMIT:
                return
            individualized = dict(colours)
            for other in sizes[cell]:
                if other != member:
                    individualized[other] = cell + 1
            search(individualized)

    search({obj: 0 for obj in structure.objects})
    return best[0]


def canonical_key(window: Window, constants: frozenset[str] = frozenset()) -> str:
    """A short hash of the canonical form: equal exactly for equivalent windows."""
    encoding = canonical_encoding(window, constants)
    return hashlib.sha1(json.dumps(encoding, separators=(",", ":")).encode()).hexdigest()[:20]


def canonical_text(window: Window, constants: frozenset[str] = frozenset()) -> dict:
    """The canonical form in readable JSON, stored in tables beside the key."""
    ops, states = canonical_encoding(window, constants)
    renamed = Window(tuple(frozenset(state) for state in states), ops)
    return renamed.as_json()


def quick_signature(window: Window) -> tuple:
    """A cheap name-free fingerprint (schemas, predicate counts per state) to reject most
    candidate windows before canonicalizing them."""
    return window.schemas, tuple(tuple(sorted(p for p, _ in state)) for state in window.states)
