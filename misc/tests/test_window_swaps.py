"""select=damage's swaps (methods/window_swaps.py): one removal traded for a unit of the agent's final plan
while that raises its cost, against an optimal prediction only."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.methods import window_swaps as ws
from adversarial_translate.adversary.oracle.fd_search import SOLVED, TIMEOUT, PlanResult
from conftest import benchmarks_root, translate
from test_window_damage import attacked_optimum


class Planner:
    """A fake session: the answer for each removal set (operators) from `costs`, recording the sets asked;
    any other set re-plans at 10 with what is left of 0, 3, 4 and 9."""

    def __init__(self, costs: dict[frozenset[int], PlanResult], optimal: bool = True) -> None:
        self.costs, self.asked = costs, []
        self.oracle = SimpleNamespace(jobs=1, planner=SimpleNamespace(optimal=optimal))

    def plan_many(self, sets, h2=False):
        self.asked += list(sets)
        return [self.costs.get(frozenset(s), PlanResult(SOLVED, 10, tuple(sorted({0, 3, 4, 9} - set(s)))))
                for s in sets]


def context(options=None, keep_solvable=True):
    """Units 0..9, unit u removes operator u, cost 1 each, budget 2."""
    units = [SimpleNamespace(operators=frozenset([u]), name=f"u{u}") for u in range(10)]
    model = SimpleNamespace(units=units, costs=[1] * 10, budget=2, keep_solvable=keep_solvable,
                            cost_of=lambda us: len(set(us)),
                            operators_of=lambda us: frozenset(us),
                            by_operator={u: (u,) for u in range(10)})
    return SimpleNamespace(model=model, budget=Budget(None), spec=SimpleNamespace(options=options or {}),
                           log=lambda line: None)


def figures():
    return {"planner_calls": 0, "swaps": 0, "swap_calls": 0, "swaps_bounded": 0, "swaps_cut_off": 0}


def test_a_swap_that_raises_the_cost_is_kept_and_the_next_pass_starts_from_its_plan():
    """Removed {0, 1}, final plan 3 4 at cost 10: {0, 3} (1 swapped for 3) costs 12 with plan 5; from
    there nothing is dearer."""
    session = Planner({frozenset([0, 3]): PlanResult(SOLVED, 12, (5,))})
    chosen, fig = [0, 1], figures()
    result = SimpleNamespace(remember=lambda answer: None)
    done = ws.improve(context(), session, result, chosen, PlanResult(SOLVED, 10, (3, 4)), [], fig, 3)
    assert chosen == [0, 3] and [answer.cost for _, answer in done] == [12] and fig["swaps"] == 1
    # the second pass: {3, 5} is bounded by the plan found without {1, 4}; {0, 5} re-plans at 10
    assert session.asked == [frozenset(s) for s in ([1, 3], [1, 4], [0, 3], [0, 5])]
    assert fig["swaps_bounded"] == 1


def test_a_known_plan_avoiding_the_swapped_set_spares_the_call():
    session = Planner({})
    known = [(10.0, frozenset([7, 8]))]  # avoids every swap of units 3, 4 for 0 or 1: no dearer than 10
    fig = figures()
    ws.improve(context(), session, SimpleNamespace(remember=lambda a: None), [0, 1],
               PlanResult(SOLVED, 10, (3, 4)), known, fig, 3)
    assert session.asked == [] and fig["swaps_bounded"] == 4


@pytest.mark.parametrize("patience,asked", [(1, 1), (2, 2)])
def test_re_plans_out_of_time_end_the_swaps(patience, asked):
    """Every swap runs out of time: the swaps stop after `patience` of them (verify= in window_damage)."""
    session = Planner({frozenset(s): PlanResult(TIMEOUT) for s in ([1, 3], [1, 4], [0, 3], [0, 4])})
    fig = figures()
    chosen = [0, 1]
    ws.improve(context(), session, SimpleNamespace(remember=lambda a: None), chosen,
               PlanResult(SOLVED, 10, (3, 4)), [], fig, patience)
    assert len(session.asked) == asked and fig["swaps_cut_off"] == asked and chosen == [0, 1]


@pytest.mark.parametrize("optimal,option,runs", [(True, None, True), (False, None, False), (True, "off", False)])
def test_swaps_run_against_an_optimal_prediction_unless_turned_off(optimal, option, runs):
    options = {} if option is None else {"swap": option}
    assert ws.swaps(context(options), Planner({}, optimal=optimal)) is runs


def test_hiking_two_walks_with_the_other_couples_tent_reach_the_optimum():
    """hiking ptesting-2-2-3 k=2, keep=solvable, an optimal agent: greedy removal reaches 12, a swap 13,
    exact's optimum (two walks, each with the other couple's tent)."""
    root = benchmarks_root()
    if root is None or not (root / "hiking-opt14-strips").is_dir():
        pytest.skip("the shared hiking benchmarks are not here")
    task = translate(root / "hiking-opt14-strips" / "domain.pddl", root / "hiking-opt14-strips" / "ptesting-2-2-3.pddl")
    spec = "k=2,method=window,planner=astar(ipdb()),keep=solvable"  # lmcut runs out of time on some swaps
    _, exact = attacked_optimum(task, "k=2,method=exact,keep=solvable")
    report, cost = attacked_optimum(task, spec)
    _, without = attacked_optimum(task, spec + ",swap=off")
    assert (exact, cost, without) == (13, 13, 12)
    assert report["damage"]["swaps"] >= 1 and report["witness_cost"] == 13
    assert any(removal["reason"].startswith("window (select=damage): swapped in") for removal in report["removals"])
