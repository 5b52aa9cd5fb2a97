"""The adversary's own search: algorithms, heuristics, the generate hook, removal mid-search."""

from __future__ import annotations

import math

import pytest

from adversarial_translate.adversary.windows.search_heuristics import make_heuristic
from adversarial_translate.adversary.windows.task_search import GOAL, STOPPED, Search, plan_with, trace
from adversarial_translate.adversary.windows.task_view import TaskView


@pytest.mark.parametrize("algorithm,heuristic", [("bfs", "blind"), ("astar", "blind"), ("astar", "goalcount")])
def test_optimal_searches_find_the_optimal_cost(translated, algorithm, heuristic):
    outcome = plan_with(TaskView(translated("p02.pddl")), algorithm, heuristic)
    assert outcome.status == GOAL and outcome.cost == 6 and outcome.expansions > 0


@pytest.mark.parametrize("algorithm,heuristic", [("astar", "add"), ("gbfs", "ff"), ("gbfs", "add")])
def test_heuristic_searches_find_valid_plans(translated, algorithm, heuristic):
    view = TaskView(translated("p04.pddl"))
    outcome = plan_with(view, algorithm, heuristic)
    assert outcome.status == GOAL
    assert view.is_goal(trace(view, outcome.plan)[-1])
    assert outcome.expansions_per_second > 0


def test_heuristic_values(translated):
    view = TaskView(translated("p02.pddl"))
    assert make_heuristic("goalcount", view)(view.init) == 2
    assert make_heuristic("blind", view)(view.init) == 0
    h_add, h_ff = make_heuristic("add", view)(view.init), make_heuristic("ff", view)(view.init)
    assert 0 < h_ff <= h_add < math.inf and h_ff <= 6
    goal_state = trace(view, plan_with(view, "bfs", "blind").plan)[-1]
    assert make_heuristic("ff", view)(goal_state) == 0


def test_hook_sees_every_successor_with_its_parent_chain_and_can_remove(translated):
    view = TaskView(translated("p02.pddl"))
    loads_of_c1 = {i for i, name in enumerate(view.names) if name.startswith("(load c1")}
    seen = []

    def hook(search, parent, op, child):
        assert view.successor(search.states[parent], op) == child
        chain = search.chain(parent, 3)
        assert chain[-1] == parent and (chain[0] == 0 or len(chain) == 3)
        seen.append(op)
        if op in loads_of_c1:
            search.remove_operator(op)
            return True
        return False

    outcome = Search(view, "bfs", "blind", on_generate=hook).run()
    assert outcome.generated == len(seen)
    assert outcome.status != GOAL  # c1 can never be loaded, so never delivered
    assert all(not view.alive[i] for i in loads_of_c1 if i in seen)


def test_stop_from_the_hook(translated):
    view = TaskView(translated("p02.pddl"))
    search = Search(view, "astar", "add", on_generate=lambda s, p, o, c: (s.stop(), True)[1])
    assert search.run().status == STOPPED
