"""The adversary's view of a SAS task: atoms, applicable operators, successors, goal test."""

from __future__ import annotations

from adversarial_translate.adversary.windows.task_view import TaskView, operator_schema, parse_atom


def test_parse_atom_and_schema():
    assert parse_atom("Atom at(c1, sfo)") == ("at", ("c1", "sfo"))
    assert parse_atom("Atom handempty()") == ("handempty", ())
    assert parse_atom("NegatedAtom at(c1, sfo)") is None
    assert parse_atom("<none of those>") is None
    assert operator_schema("(unload c5 p2 phx)") == ("unload", ("c5", "p2", "phx"))


def test_initial_atoms_and_goal(translated):
    view = TaskView(translated("p02.pddl"))
    atoms = view.true_atoms(view.init)
    assert {("at", ("c1", "sfo")), ("at", ("c2", "jfk")), ("at", ("p1", "sfo")), ("at", ("p2", "jfk"))} <= atoms
    assert not any(p == "in" for p, _ in atoms)
    assert not view.is_goal(view.init) and view.goal_count(view.init) == 2


def test_applicable_matches_a_scan_of_all_operators(translated):
    view = TaskView(translated("p04.pddl"))
    state = view.init
    for _ in range(6):
        scan = {i for i, op in enumerate(view.operators) if all(state[v] == x for v, x in op.pre)}
        assert set(view.applicable(state)) == scan
        state = view.successor(state, min(scan))


def test_successor_and_removal(translated):
    task = translated("p02.pddl")
    view = TaskView(task)
    load = next(i for i, name in enumerate(view.names) if name == "(load c1 p1 sfo)")
    assert load in set(view.applicable(view.init))
    after = view.successor(view.init, load)
    assert ("in", ("c1", "p1")) in view.true_atoms(after)
    assert ("at", ("c1", "sfo")) not in view.true_atoms(after)
    view.remove(load)
    assert load not in set(view.applicable(view.init))
