"""oracle/symbolic/astar.py: A* over the whole task's goal distances gives the optimum of every attacked task.

A small task with zero-cost operators is checked against Dijkstra on its explicit state space (written
here, not the code under test), for every removal set of up to two operators; real tasks against the
bidirectional search (itself checked against FD in test_symbolic.py)."""

from __future__ import annotations

import heapq
import itertools
import math
from pathlib import Path

import pytest

from adversarial_translate.adversary.oracle import symbolic

pytestmark = pytest.mark.skipif(not symbolic.available(), reason="dd with CUDD is not installed")

from conftest import AIR_CARGO, DOMAIN, benchmarks_root, translate  # noqa: E402


def key_task():
    """Five rooms in a row; a key in room 2 (picked up for free); the door into room 4 needs it; free and
    dear corridors, so zero-cost steps lie on the optimal plans and removals change them."""
    from adversarial_translate.adversary.oracle.symbolic.sas_text import Operator, Task
    ops = [Operator("pick", [(0, 2), (1, 0)], [(1, 1)], 0)]
    for a, b, cost in ((0, 1, 1), (1, 2, 0), (0, 2, 3), (2, 3, 2), (1, 3, 5), (3, 2, 0), (2, 1, 1)):
        ops.append(Operator(f"go {a} {b}", [(0, a)], [(0, b)], cost))
    ops.append(Operator("door", [(0, 3), (1, 1)], [(0, 4)], 1))
    ops.append(Operator("break door", [(0, 3)], [(0, 4)], 7))
    return Task(ranges=[5, 2], mutexes=[], init=[0, 0], goal=[(0, 4)], operators=ops)


def dijkstra(task, removed) -> float:
    start = tuple(task.init)
    best = {start: 0}
    queue = [(0, start)]
    while queue:
        g, state = heapq.heappop(queue)
        if g > best[state]:
            continue
        if all(state[var] == value for var, value in task.goal):
            return g
        for index, op in enumerate(task.operators):
            if index in removed or any(state[var] != value for var, value in op.pre):
                continue
            after = list(state)
            for var, value in op.eff:
                after[var] = value
            after = tuple(after)
            if g + op.cost < best.get(after, math.inf):
                best[after] = g + op.cost
                heapq.heappush(queue, (g + op.cost, after))
    return math.inf


def replay(task, plan, removed) -> float:
    state, cost = list(task.init), 0
    for index in plan:
        op = task.operators[index]
        assert index not in removed and all(state[var] == value for var, value in op.pre)
        for var, value in op.eff:
            state[var] = value
        cost += op.cost
    assert all(state[var] == value for var, value in task.goal)
    return cost


def test_astar_is_optimal_for_every_removal_set_of_a_task_with_zero_cost_steps():
    from adversarial_translate.adversary.oracle.symbolic.astar import AStar
    from adversarial_translate.adversary.oracle.symbolic.search import Search
    from adversarial_translate.adversary.oracle.symbolic.encoding import Encoding
    task = key_task()
    enc = Encoding(task)
    layers = goal_distances(enc)
    assert layers is not None and [d for d, _ in layers] == sorted(d for d, _ in layers)
    indices = range(len(task.operators))
    sets = [frozenset(c) for size in range(3) for c in itertools.combinations(indices, size)]
    finite = 0
    for removed in sets:
        want = dijkstra(task, removed)
        got = AStar(enc, layers, removed).run()
        assert got.cost == want, removed
        if want < math.inf:
            finite += 1
            assert replay(task, got.plan, removed) == want
            assert AStar(enc, layers, removed, bound=want).run().cost == math.inf  # exclusive, as FD's
            assert AStar(enc, layers, removed, bound=want + 1).run().cost == want
        else:
            assert got.proved_unsolvable
    assert 0 < finite < len(sets)


def goal_distances(enc):
    from adversarial_translate.adversary.oracle.symbolic.distances import exhaust
    from adversarial_translate.adversary.oracle.symbolic.search import Search
    layers = exhaust(Search(enc), 60)
    assert layers is not None
    return layers


def real_tasks():
    tasks = [("air-cargo p04", DOMAIN, AIR_CARGO / "p04.pddl")]
    root = benchmarks_root()
    if root is not None and (root / "hiking-opt14-strips" / "ptesting-1-2-4.pddl").is_file():
        tasks.append(("hiking 1-2-4", root / "hiking-opt14-strips" / "domain.pddl",
                      root / "hiking-opt14-strips" / "ptesting-1-2-4.pddl"))
    return tasks


@pytest.mark.parametrize("name, domain, problem", real_tasks(), ids=[t[0] for t in real_tasks()])
def test_astar_agrees_with_the_bidirectional_search(name, domain, problem):
    from adversarial_translate.adversary.oracle.render import SASText
    from adversarial_translate.adversary.oracle.symbolic import sas_text
    from adversarial_translate.adversary.oracle.symbolic.astar import AStar
    from adversarial_translate.adversary.oracle.symbolic.encoding import Encoding
    from adversarial_translate.adversary.oracle.symbolic.search import Search
    task = sas_text.read(SASText(translate(domain, problem)).render())
    enc = Encoding(task)
    layers = goal_distances(enc)
    base = Search(enc).run()
    plan_ops = sorted(set(base.plan))[:6]
    sets = [frozenset()] + [frozenset([op]) for op in plan_ops] + \
        [frozenset(pair) for pair in itertools.combinations(plan_ops, 2)]
    for removed in sets:
        want, got = Search(enc, removed).run(), AStar(enc, layers, removed).run()
        assert got.cost == want.cost, (name, removed)
        if got.cost < math.inf:
            assert replay(task, got.plan, removed) == got.cost


@pytest.mark.parametrize("in_a_file", [False, True], ids=["removed in the argument", "removed in a file"])
def test_the_oracle_keeps_the_layers_and_answers_as_fd(in_a_file, monkeypatch):
    from adversarial_translate.adversary.core.budget import Budget
    from adversarial_translate.adversary.oracle import fd_search
    from adversarial_translate.adversary.oracle.fd_search import Oracle
    if in_a_file:
        monkeypatch.setattr(fd_search, "MAX_ARGUMENT_CHARS", 0)
    from adversarial_translate.adversary.oracle.planner_config import SYMBOLIC, from_text
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    ours = Oracle(task, from_text(SYMBOLIC), Budget(120), jobs=1)
    reference = Oracle(task, from_text("astar(blind())"), Budget(120), jobs=1)
    try:
        base = ours.solve()
        indices = list((Path(ours._workdir.name) / "symbolic-layers").glob("*/layers.json"))
        assert len(indices) == 1 and '"complete": true' in indices[0].read_text()
        for op in sorted(set(base.plan)):
            got, want = ours.solve({op}), reference.solve({op})
            assert (got.status, got.cost) == (want.status, want.cost), op
        assert not list(Path(ours._workdir.name).glob("*.removed"))
    finally:
        ours.close()
        reference.close()
