"""oracle/symbolic/distances.py: the whole task's goal distances, stored by one call and read by the next."""

from __future__ import annotations

import pytest

from adversarial_translate.adversary.oracle import symbolic

pytestmark = pytest.mark.skipif(not symbolic.available(), reason="dd with CUDD is not installed")

from test_symbolic_astar import key_task  # noqa: E402


def test_the_layers_are_exact_goal_distances_and_read_back_in_a_new_manager(tmp_path):
    from adversarial_translate.adversary.oracle.symbolic.distances import DistanceStore, exhaust
    from adversarial_translate.adversary.oracle.symbolic.encoding import Encoding
    from adversarial_translate.adversary.oracle.symbolic.search import Search
    from test_symbolic_astar import dijkstra
    task = key_task()
    enc = Encoding(task)
    store = DistanceStore(tmp_path, enc)
    assert store.stored() is False
    store.save(exhaust(Search(enc), 60))
    fresh = Encoding(task)  # as the next call has it: its own BDD manager
    layers = DistanceStore(tmp_path, fresh).stored()
    assert layers and [d for d, _ in layers] == sorted({d for d, _ in layers})
    for distance, layer in layers:  # every state of a layer is that far from the goal (rooms x key)
        for room in range(5):
            for key in range(2):
                state = fresh.fact(0, room) & fresh.fact(1, key)
                if state & layer != fresh.bdd.false:
                    task.init = [room, key]
                    assert dijkstra(task, frozenset()) == distance, (room, key)


def test_a_backward_search_cut_short_is_remembered_and_its_search_goes_on(tmp_path):
    from adversarial_translate.adversary.oracle.symbolic import distances
    from adversarial_translate.adversary.oracle.symbolic.encoding import Encoding
    from adversarial_translate.adversary.oracle.symbolic.search import Search
    from test_symbolic_astar import dijkstra
    task = key_task()
    enc = Encoding(task)
    search = Search(enc)
    assert distances.exhaust(search, -1.0) is None  # no CPU at all for it
    store = distances.DistanceStore(tmp_path, enc)
    store.save(None)
    assert store.stored() is None
    store.save(distances.exhaust(Search(enc), 60))  # a later call does not overwrite what was found first
    assert store.stored() is None
    search.expand(search.sides[1])  # some backward work done, then the search as usual
    assert search.run().cost == dijkstra(task, frozenset())


def test_other_values_of_the_unwritten_variables_are_kept_apart(tmp_path):
    from adversarial_translate.adversary.oracle.symbolic.distances import DistanceStore, exhaust
    from adversarial_translate.adversary.oracle.symbolic.search import Search
    from adversarial_translate.adversary.oracle.symbolic.encoding import Encoding
    from adversarial_translate.adversary.oracle.symbolic.sas_text import Operator
    task = key_task()
    task.ranges.append(2)  # a switch no operator writes, that the door needs
    task.init.append(1)
    task.operators[-2] = Operator("door", [(0, 3), (1, 1), (2, 1)], [(0, 4)], 1)
    enc = Encoding(task)
    DistanceStore(tmp_path, enc).save(exhaust(Search(enc), 60))
    task.init[2] = 0
    assert DistanceStore(tmp_path, Encoding(task)).stored() is False
