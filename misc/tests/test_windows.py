"""Windows: normalization, canonical form and equivalence (the paper's air-cargo example)."""

from __future__ import annotations

import random

from adversarial_translate.adversary.windows.canonical import canonical_key, normalize, quick_signature


def at(x, y):
    return ("at", (x, y))


def inside(x, y):
    return ("in", (x, y))


# The paper's first window: p1 flies JFK->PHX, p2 flies PHL->PHX, c4 is unloaded from p2 at PHX;
# p9 at SFO never changes (normalization drops it).
STATES = [{at("p1", "jfk"), at("p2", "phl"), inside("c4", "p2"), at("p9", "sfo")},
          {at("p1", "phx"), at("p2", "phl"), inside("c4", "p2"), at("p9", "sfo")},
          {at("p1", "phx"), at("p2", "phx"), inside("c4", "p2"), at("p9", "sfo")},
          {at("p1", "phx"), at("p2", "phx"), at("c4", "phx"), at("p9", "sfo")}]
OPS = [("fly", ("p1", "jfk", "phx")), ("fly", ("p2", "phl", "phx")), ("unload", ("c4", "p2", "phx"))]
# The paper's bijection: f(p1)=p3, f(JFK)=SFO, f(PHX)=LAS, f(p2)=p1, f(PHL)=PHX, f(c4)=c5.
PAPER_F = {"p1": "p3", "jfk": "sfo", "phx": "las", "p2": "p1", "phl": "phx", "c4": "c5", "p9": "p7", "sfo": "ord"}


def rename(states, ops, f):
    return ([{(p, tuple(f.get(a, a) for a in args)) for p, args in s} for s in states],
            [(schema, tuple(f.get(a, a) for a in args)) for schema, args in ops])


def key(states, ops, constants=frozenset()):
    return canonical_key(normalize(states, ops), constants)


def test_normalization_drops_atoms_common_to_all_states():
    window = normalize(STATES, OPS)
    assert all(at("p9", "sfo") not in s for s in window.states)
    assert window.states[0] == {at("p1", "jfk"), at("p2", "phl"), inside("c4", "p2")}


def test_paper_example_windows_are_equivalent():
    states, ops = rename(STATES, OPS, PAPER_F)
    assert states[3] == {at("p3", "las"), at("p1", "las"), at("c5", "las"), at("p7", "ord")}
    assert key(states, ops) == key(STATES, OPS)


def test_any_renaming_and_atom_order_gives_the_same_form():
    reference = key(STATES, OPS)
    names = sorted({a for _, args in OPS for a in args} | {"p9", "sfo"})
    rng = random.Random(1)
    for _ in range(30):
        shuffled = names[:]
        rng.shuffle(shuffled)
        states, ops = rename(STATES, OPS, dict(zip(names, [f"x{n}" for n in shuffled])))
        states = [set(rng.sample(sorted(s), len(s))) for s in states]
        assert key(states, ops) == reference


def test_windows_that_must_not_match():
    reference = key(STATES, OPS)
    # c4 is in the plane that flew first, and is unloaded from it: no bijection maps one onto the other
    other = [{at("p1", "jfk"), at("p2", "phl"), inside("c4", "p1")},
             {at("p1", "phx"), at("p2", "phl"), inside("c4", "p1")},
             {at("p1", "phx"), at("p2", "phx"), inside("c4", "p1")},
             {at("p1", "phx"), at("p2", "phx"), at("c4", "phx")}]
    assert key(other, OPS[:2] + [("unload", ("c4", "p1", "phx"))]) != reference
    # same states, operators in another order
    assert key(STATES, [OPS[1], OPS[0], OPS[2]]) != reference
    assert key(STATES, [("fly", OPS[0][1]), ("fly", OPS[1][1]), ("load", OPS[2][1])]) != reference
    # both planes fly from the same airport: two objects merged into one
    merged = rename(STATES, OPS, {"phl": "jfk"})
    assert key(*merged) != reference
    # one fewer state
    assert key(STATES[:3], OPS[:2]) != reference


def test_constants_are_never_renamed():
    renamed = rename(STATES, OPS, {"phx": "las"})
    assert key(*renamed) == key(STATES, OPS)
    assert key(*renamed, constants=frozenset({"phx", "las"})) != key(STATES, OPS, frozenset({"phx", "las"}))
    assert key(STATES, OPS, frozenset({"phx"})) == key(STATES, OPS, frozenset({"phx"}))


def test_symmetric_objects_are_canonical():
    # two cargos loaded into the same plane in either order: renaming them is an automorphism
    s = [{at("a", "x"), at("b", "x")}, {inside("a", "p"), at("b", "x")}, {inside("a", "p"), inside("b", "p")}]
    ops = [("load", ("a", "p", "x")), ("load", ("b", "p", "x"))]
    swapped = rename(s, ops, {"a": "b", "b": "a"})
    assert key(s, ops) == key(*swapped)
    assert quick_signature(normalize(s, ops)) == quick_signature(normalize(*swapped))
