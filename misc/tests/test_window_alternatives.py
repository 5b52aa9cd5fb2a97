"""select=damage's alternatives (methods/window_alternatives.py): interchangeable operators are removed
together where one at a time raises nothing, and a pair that would spend the rest of the budget gives
way to the greedy round it would replace when that round does better."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.methods import window_damage as wd
from adversarial_translate.adversary.methods.window_alternatives import Group
from adversarial_translate.adversary.oracle.fd_search import SOLVED, PlanResult
from conftest import REPO, translate
from test_window_damage import attacked_optimum

TASKS = REPO / "misc" / "tests" / "tasks"
WINDOW = "k=2,method=window,planner=astar(lmcut()),keep=solvable"


def k2_attacks(problem: str) -> tuple[dict, float, float, dict, float, float]:
    """Exact's, bruteforce's, window's and window's without alternatives (nor swaps) k=2 keep=solvable attacks on a task of
    the bridges domain: (exact's report, its cost, bruteforce's cost, window's report, its cost, the cost
    without alternatives)."""
    task = translate(TASKS / "bridges-domain.pddl", TASKS / problem)
    exact, exact_cost = attacked_optimum(task, "k=2,method=exact,keep=solvable")
    _, brute_cost = attacked_optimum(task, "k=2,method=bruteforce,keep=solvable")
    report, cost = attacked_optimum(task, WINDOW)
    _, without = attacked_optimum(task, WINDOW + ",alternatives=off,swap=off")
    return exact, exact_cost, brute_cost, report, cost, without


def test_two_interchangeable_bridges_go_together_where_greedy_removal_finds_one_detour():
    """bridges.pddl: optimum 2; the best single removal (b-c) costs 3, either bridge alone nothing, both 5.
    Exact's k=2 optimum is the pair; bruteforce and window without alternatives reach 3."""
    exact, exact_cost, brute_cost, report, cost, without = k2_attacks("bridges.pddl")
    assert (exact_cost, brute_cost, without) == (5, 3, 3)
    assert cost == exact_cost and sorted(report["removed"]) == sorted(exact["removed"])
    assert report["damage"]["alternatives_taken"] == 1
    assert all("alternatives, removed together" in removal["reason"] for removal in report["removals"])
    assert report["witness_cost"] == 5


def test_where_no_single_removal_raises_the_cost_every_candidate_starts_a_group():
    """bridges-late.pddl: optimum 5, no single removal nor pair of walks raises it; the bridges come after
    the best three candidates (walks), and removing both costs 8, exact's (and bruteforce's) k=2 optimum (hiking
    ptesting-1-2-3 k=4, the optimal agent: the four drive_tent actions from place0 to place1)."""
    _, exact_cost, brute_cost, report, cost, without = k2_attacks("bridges-late.pddl")
    assert (exact_cost, brute_cost, without) == (8, 8, 5)
    assert cost == 8 and sorted(report["removed"]) == ["(cross a b b1)", "(cross a b b2)"]
    assert report["damage"]["alternatives_tried"] > 3


def test_a_fallback_whose_removal_leaves_no_plan_is_passed_over_for_one_of_another_schema():
    """bridges-fallback.pddl: optimum 3; the dearest single (c-g) costs 5 and greedy then reaches 6. Without
    b1 (or b3) the agent crosses b2 and walks x-v-c; both bridges leave no plan, so the group passes b2
    over for a walk of that detour: 8, exact's k=2 optimum (data-network p01 k=2, the optimal agent: a
    send, then a load at another memory level, 105 -> 137)."""
    _, exact_cost, brute_cost, report, cost, without = k2_attacks("bridges-fallback.pddl")
    assert (exact_cost, brute_cost, without) == (8, 6, 6)
    assert cost == 8 and report["damage"]["alternatives_taken"] == 1 and report["witness_cost"] == 8
    assert [name.split()[0] for name in sorted(report["removed"])] == ["(cross", "(walk"]


def test_with_budget_for_one_removal_no_group_is_grown():
    task = translate(TASKS / "bridges-domain.pddl", TASKS / "bridges.pddl")
    report, cost = attacked_optimum(task, WINDOW.replace("k=2", "k=1"))
    assert cost == 3 and report["damage"]["alternatives_tried"] == 0 and report["damage"]["alternatives_calls"] == 0


@pytest.mark.parametrize("next_round,taken", [(22, False), (18, True)])
def test_a_pair_spending_the_rest_of_the_budget_gives_way_to_a_better_greedy_round(monkeypatch, next_round, taken):
    """Plan cost 10, budget 2: the pair re-plans at 19 (4.5 per unit), the best single at 12 (2). The round
    greedy removal would play after the single (its removal, its re-plan's plan, the budget left) gives
    22: the single goes (tetris p02-4 k=2, an optimal agent); at 18 the pair."""
    pair = Group([5, 6], PlanResult(SOLVED, 19, (7,)))
    pair.gain = 4.5
    monkeypatch.setattr(wd, "best_group", lambda *args: pair)
    units = [SimpleNamespace(operators=frozenset([op])) for op in range(8)]
    model = SimpleNamespace(units=units, costs=[1] * 8, budget=2, keep_solvable=True,
                            cost_of=lambda us: len(set(us)))
    context = SimpleNamespace(model=model, budget=Budget(None), spec=SimpleNamespace(options={}))
    single = wd.Candidate(1, 0, 0, 0, 0)
    picked = (single, PlanResult(SOLVED, 12, (1, 2)))
    asked = []

    def next_pick(after, answer, skip, spent):
        asked.append((after, answer, skip, spent))
        return wd.Candidate(1, 0, 0, 0, 1), PlanResult(SOLVED, next_round, (7,))

    base = PlanResult(SOLVED, 10, (0, 3))
    figures = {"planner_calls": 0, "skipped_by_plan": 0, "alternatives_taken": 0}
    group = wd._group_instead(context, None, None, frozenset(), base, [single], [single], [picked[1]], picked,
                              3, set(), 0, figures, next_pick)
    assert (group is pair) is taken
    assert asked == [(frozenset([0]), picked[1], {0}, 1)]


@pytest.mark.parametrize("remaining,pace,expected", [(None, 50.0, False), (38.0, 22.0, True), (45.0, 22.0, False),
                                                     (100.0, 40.0, True)])
def test_groups_wait_where_the_time_left_is_short_of_the_rounds_still_to_come(remaining, pace, expected):
    """Budget 2 after this round's removal: groups need a round's time and the last removal one more
    (floortile p03-4-3-2 k=2, the paper's agent: a 22 s round, 38 s left); with units of cost 2, budget 6
    leaves two more removals after this round's, so 100 s is short of three 40 s rounds."""
    elapsed = 10.0 + pace
    clock = SimpleNamespace(remaining=lambda: remaining, elapsed=lambda: elapsed)
    costs, budget = ([1] * 4, 2) if pace != 40.0 else ([2] * 4, 6)
    context = SimpleNamespace(budget=clock, model=SimpleNamespace(budget=budget, costs=costs))
    assert wd._no_time_for_groups(context, 10.0, 0) is expected
