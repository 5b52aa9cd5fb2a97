"""The Unified Planning compiler, end to end: attack a UP problem, solve it with UP's Fast Downward
engine (up-fast-downward), validate with UP's validator, map the plan back.

The oracle is the road map itself: every grounded operator of the problem below is one edge (Move
along a road, Ride on a bus line) and every static fact one edge too, so the optimal attack with k
removals is the worst shortest path over all sets of at most k edges, found here by Dijkstra
without our code or FD.
"""

from __future__ import annotations

import heapq
import itertools
import math
import warnings

import pytest
from unified_planning.engines import CompilationKind, PlanGenerationResultStatus, ValidationResultStatus
from unified_planning.exceptions import UPUnsupportedProblemTypeError, UPUsageError
from unified_planning.shortcuts import (BoolType, Compiler, Fluent, InstantaneousAction, IntType,
                                        MinimizeActionCosts, Not, Object, OneshotPlanner, Or, PlanValidator,
                                        Problem, UserType, get_environment)

from adversarial_translate.export import up_compiler
from conftest import REPO, check_report

START, GOAL = "Depot", "d"
ROADS = {("Depot", "1st"): 1, ("1st", "d"): 1, ("Depot", "c"): 2, ("c", "d"): 2, ("1st", "c"): 1}
BUS_LINES, BUS_FARE = [("c", "d"), ("Depot", "1st")], 2
# (action, from, to) -> cost; "1st" is no PDDL name, so PDDLWriter renames it
EDGES = {**{("Move", *road): cost for road, cost in ROADS.items()},
         **{("Ride", *line): BUS_FARE for line in BUS_LINES}}
FACT_OF = {"Move": "connected", "Ride": "bus_line"}  # the static fact each edge needs

get_environment().credits_stream = None
up_compiler.register()


def road_map(extra: str | None = None) -> Problem:
    """Move and Ride from Depot to d; costs from a static function and a constant (1 for other actions).
    `extra`: "honk", plus an action with a conditional effect, which the exact methods do not handle;
    "walk", plus Walk along a road or a bus line, a disjunctive precondition (FD makes two operators
    of one name where both are); "stackelberg", Move and Ride as follower actions attack_move and
    attack_ride, and a leader action fix_close that closes a road (attack_move needs it open)."""
    loc = UserType("Loc")
    at = Fluent("at", BoolType(), l=loc)
    relation = {name: Fluent(name, BoolType(), a=loc, b=loc) for name in (*FACT_OF.values(), "closed")}
    road_cost = Fluent("road_cost", IntType(), a=loc, b=loc)
    problem = Problem("road_map")
    for fluent in (at, *relation.values()):
        problem.add_fluent(fluent, default_initial_value=False)
    problem.add_fluent(road_cost, default_initial_value=0)
    places = {name: Object(name, loc) for name in ["Depot", "1st", "c", "d"]}
    problem.add_objects(places.values())

    def travel(name: str, *conditions) -> InstantaneousAction:
        action = InstantaneousAction(name, src=loc, dst=loc)
        action.add_precondition(at(action.src))
        for condition in conditions:
            action.add_precondition(condition(action.src, action.dst))
        action.add_effect(at(action.dst), True)
        action.add_effect(at(action.src), False)
        problem.add_action(action)
        return action

    leader = extra == "stackelberg"
    names = {name: f"attack_{name.lower()}" if leader else name for name in FACT_OF}
    road = [relation["connected"]]
    if leader:
        road.append(lambda a, b: Not(relation["closed"](a, b)))
    move = travel(names["Move"], *road)
    ride = travel(names["Ride"], relation["bus_line"])
    if leader:
        close = InstantaneousAction("fix_close", a=loc, b=loc)
        close.add_precondition(relation["connected"](close.a, close.b))
        close.add_effect(relation["closed"](close.a, close.b), True)
        problem.add_action(close)
    elif extra == "walk":
        travel("Walk", lambda a, b: Or(relation["connected"](a, b), relation["bus_line"](a, b)))
    elif extra == "honk":
        honk = InstantaneousAction("Honk", here=loc)
        honk.add_effect(at(places[GOAL]), True, condition=at(places["c"]))
        problem.add_action(honk)
    for (action_name, a, b), cost in EDGES.items():
        problem.set_initial_value(relation[FACT_OF[action_name]](places[a], places[b]), True)
        if action_name == "Move":
            problem.set_initial_value(road_cost(places[a], places[b]), cost)
    problem.set_initial_value(at(places[START]), True)
    problem.add_goal(at(places[GOAL]))
    problem.add_quality_metric(MinimizeActionCosts({move: road_cost(move.src, move.dst), ride: BUS_FARE},
                                                   default=1))
    return problem


def shortest(edges: dict) -> float:
    """Dijkstra from START to GOAL (inf: unreachable)."""
    best, queue = {START: 0}, [(0, START)]
    while queue:
        cost, place = heapq.heappop(queue)
        if place == GOAL:
            return cost
        for (_, a, b), step in edges.items():
            if a == place and cost + step < best.get(b, math.inf):
                best[b] = cost + step
                heapq.heappush(queue, (cost + step, b))
    return math.inf


def without(removed) -> dict:
    return {edge: cost for edge, cost in EDGES.items() if edge not in removed}


def worst_attack(k: int) -> tuple[float, set[frozenset]]:
    """The optimal attack's value and every set of at most k edges that attains it."""
    sets = [frozenset(s) for size in range(k + 1) for s in itertools.combinations(EDGES, size)]
    value = {s: shortest(without(s)) for s in sets}
    worst = max(value.values())
    return worst, {s for s, v in value.items() if v == worst}


def attack(problem: Problem, spec: str):
    with Compiler(name="adversary", params={"spec": spec}) as adversary:
        result = adversary.compile(problem)
    return result, check_report(up_compiler.report_of(result))


def guarded(attacked: Problem, kind: str = "blocked") -> set[tuple[str, str, str]]:
    """(action, from, to) for which the attacked problem's initial state makes <kind>_<action> true:
    the groundings it forbids (blocked) or, with pddl=positive, permits (allowed)."""
    return {(fluent.fluent().name.removeprefix(f"{kind}_"), *(arg.object().name for arg in fluent.args))
            for fluent, value in attacked.explicit_initial_values.items()
            if fluent.fluent().name.startswith(f"{kind}_") and value.bool_constant_value()}


def step_of(action_instance) -> tuple[str, ...]:
    return (action_instance.action.name, *(str(p) for p in action_instance.actual_parameters))


def solve(problem: Problem):
    with OneshotPlanner(name="fast-downward-opt") as planner:
        return planner.solve(problem)


def validated_cost(problem: Problem, plan) -> float:
    """The plan's cost by UP's validator, which must find it valid."""
    with PlanValidator(problem_kind=problem.kind) as validator:
        result = validator.validate(problem, plan)
    assert result.status == ValidationResultStatus.VALID, result.reason
    return float(str(list(result.metric_evaluations.values())[0]))


def check_solved(problem: Problem, result, expected_cost: float, removed: set[tuple[str, ...]]) -> None:
    """The attacked problem's optimal plan is valid there and avoids `removed`; mapped back, it is a
    plan of `problem` made of its own actions, of the same cost."""
    planned = solve(result.problem)
    assert planned.status == PlanGenerationResultStatus.SOLVED_OPTIMALLY
    assert validated_cost(result.problem, planned.plan) == expected_cost
    original_plan = planned.plan.replace_action_instances(result.map_back_action_instance)
    assert all(any(step.action is action for action in problem.actions) for step in original_plan.actions)
    assert validated_cost(problem, original_plan) == expected_cost
    assert not {step_of(step) for step in original_plan.actions} & removed


def test_the_engines_are_in_the_factory():
    up_compiler.register()  # twice: harmless
    engines = get_environment().factory.engines
    assert engines.count("adversary") == 1 and "fast-downward-opt" in engines
    with Compiler(name="adversary", params={"spec": "k=1"}) as adversary:
        assert isinstance(adversary, up_compiler.AdversaryCompiler)
    # never picked for one of UP's own compilation kinds
    with Compiler(problem_kind=road_map().kind, compilation_kind=CompilationKind.GROUNDING) as grounder:
        assert grounder.name != "adversary"


@pytest.mark.parametrize("k", [1, 2, 3])
def test_exact_attack_is_the_worst_shortest_path(k):
    problem = road_map()
    result, report = attack(problem, f"k={k},method=exact")
    assert problem == road_map() != result.problem  # the original problem is untouched
    worst, worst_sets = worst_attack(k)
    assert shortest(EDGES) == validated_cost(problem, solve(problem).plan) == 2
    assert report["base_cost"] in (2, None if k == 3 else 2)  # k=3: a relaxed landmark, no planner call
    assert report["proved"] is True
    removed = guarded(result.problem)
    assert len(removed) == len(report["removed"]) and frozenset(removed) in worst_sets
    assert any("removed operator 1:" in message.message for message in result.log_messages)
    if worst == math.inf:  # k=3: the three ways into d
        assert report["unsolvable"] is True and report["optimum"] is None
        assert solve(result.problem).status == PlanGenerationResultStatus.UNSOLVABLE_PROVEN
    else:
        assert report["optimum"] == worst == 4
        check_solved(problem, result, worst, removed)


def test_positive_encoding_has_no_negative_preconditions():
    problem = road_map()
    result, report = attack(problem, "k=2,method=exact,pddl=positive")
    assert not result.problem.kind.has_negative_conditions() and not guarded(result.problem)
    removed = guarded(attack(problem, "k=2,method=exact")[0].problem)  # the same attack, blocked
    actions = {action for action, *_ in removed}
    assert len(removed) == 2
    assert guarded(result.problem, "allowed") == {edge for edge in EDGES if edge[0] in actions} - removed
    assert report["optimum"] == worst_attack(2)[0] == 4
    check_solved(problem, result, 4, removed)


def test_fact_attack_deletes_the_static_fact():
    problem = road_map()
    result, report = attack(problem, "k=1,unit=fact,method=exact")
    deleted = {(name, *(arg.object().name for arg in fact.args))
               for fact, value in problem.initial_values.items()
               if (name := fact.fluent().name) in FACT_OF.values() and value.bool_constant_value()
               and not result.problem.initial_value(fact).bool_constant_value()}
    worst, worst_sets = worst_attack(1)
    assert [fact for unit in report["units"] for fact in unit["facts"]] == ["(connected o_1st d)"]
    assert deleted == {("connected", "1st", "d")}
    assert {frozenset({("Move", "1st", "d")})} == worst_sets
    assert report["optimum"] == worst == 4
    check_solved(problem, result, worst, {("Move", "1st", "d")})


def test_bruteforce_with_keep_solvable_leaves_a_plan():
    problem = road_map()
    result, report = attack(problem, "k=3,keep=solvable,method=bruteforce")
    removed = guarded(result.problem)
    assert len(removed) == len(report["removed"]) == 3
    optimum = shortest(without(removed))  # what the blocked groundings leave, by Dijkstra
    assert math.isfinite(optimum) and optimum <= report["witness_cost"]
    check_solved(problem, result, optimum, removed)


@pytest.mark.parametrize("spec, says", [
    ("k=two", "bad spec 'k=two': bad value for k: expected an integer, got 'two'"),
    ("k=1,method=nope", "bad spec 'k=1,method=nope': unknown method 'nope'"),
    ({}, "the SPEC is a string parameter"),
])
def test_a_bad_spec_is_one_line_when_the_engine_is_made(spec, says):
    with pytest.raises(UPUsageError) as raised:
        Compiler(name="adversary", params=spec if isinstance(spec, dict) else {"spec": spec})
    message = str(raised.value)
    assert message.startswith(f"adversary: {says}") and "\n" not in message
    assert raised.value.__cause__ is None


def test_errors_of_the_attack_are_up_errors():
    named_fly = r"^adversary: surface pattern \(fly \* \* \*\) names 'fly'"
    with pytest.raises(UPUsageError, match=named_fly) as raised:
        attack(road_map(), "k=1,surface=(fly * * *)")
    assert raised.value.__suppress_context__
    with Compiler(name="adversary", params={"spec": "k=1"}) as adversary, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # UP warns first: the engine was asked for by name
        with pytest.raises(UPUsageError, match="compiles only its own kind ADVERSARY_ATTACK"):
            adversary.compile(road_map(), CompilationKind.GROUNDING)
    with pytest.raises(UPUnsupportedProblemTypeError, match="^adversary: .*conditional effects"):
        attack(road_map("honk"), "k=1,method=exact")
    # list removes one of the two operators FD made of (walk c d): no grounding UP can block
    with pytest.raises(UPUnsupportedProblemTypeError, match="^adversary: .*disjunctive precondition"):
        attack(road_map("walk"), "k=1,method=list,ops=(walk c d)")


def test_a_stackelberg_task_becomes_the_followers_task():
    """The leader closes roads (fix_close, cost 1 each): its best k=1 move is the worst road to lose."""
    problem = road_map("stackelberg")
    result, report = attack(problem, "k=1,method=exact")
    assert report["unit"] == "stackelberg" and report["proved"]
    assert [action.name for action in result.problem.actions] == ["attack_move", "attack_ride"]
    worst = max(shortest(without({edge})) for edge in EDGES if edge[0] == "Move")
    removed = guarded(result.problem)
    assert report["optimum"] == worst == 4 and removed == {("attack_move", "1st", "d")}
    check_solved(problem, result, worst, removed)


def test_the_readme_example_runs():
    text = (REPO / "README.md").read_text()
    start = text.index("```python\n", text.index("### Unified Planning")) + len("```python\n")
    names = {"problem": road_map()}
    exec(text[start:text.index("```\n", start)], names)
    # a plan of the attacked problem (by lama-first, not optimal): no cheaper than the attacked optimum
    assert validated_cost(names["problem"], names["original_plan"]) >= names["report"]["optimum"] == 4
