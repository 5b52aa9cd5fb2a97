"""The execution loop against the online adversary, in process, on real tasks with FD's search."""

import pytest

from adversarial_translate.adversary.attack import parse
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.online import loop
from adversarial_translate.adversary.online.report import build_online_report, plan_text
from adversarial_translate.adversary.online.world import World
from conftest import AIR_CARGO, DOMAIN, REPO, benchmarks_root, check_report, translate

AGENT = ["--search", "astar(lmcut())"]
ROADS = REPO / "misc" / "tests" / "tasks"


def online(problem, spec, domain=DOMAIN, agent=AGENT):
    task = translate(domain, problem)
    run = loop.run_online(task, parse(spec), Budget(None), agent, log=lambda line: None,
                          pddl=(str(domain), str(problem)))
    return task, run


def check_execution(task, run):
    """The trajectory is applicable from the initial state, never uses a unit after its removal, and
    (at the goal) reaches it; the budget is kept."""
    world = World(task)
    state = world.initial
    gone_at = {}
    for intervention in run.interventions:
        for op in run.model.operators_of(intervention.units):
            gone_at.setdefault(op, intervention.step)
    for step, op in enumerate(run.trajectory):
        assert world.applicable(op, state)
        assert gone_at.get(op, len(run.trajectory) + 1) > step, "an operator was applied after its removal"
        state = world.apply(op, state)
    assert world.is_goal(state) == (run.ending == loop.GOAL)
    assert run.spent == run.model.cost_of(run.removed_units) <= run.model.budget


@pytest.mark.parametrize("threat", ["informed", "agent-heuristic", "blackbox"])
@pytest.mark.parametrize("k", [0, 1, 2])
def test_runs_are_executions_of_the_task_within_budget(threat, k):
    task, run = online(AIR_CARGO / "p04.pddl", f"k={k},mode=online,threat={threat}")
    check_execution(task, run)
    assert run.ending == loop.GOAL or k > 0
    if k == 0:
        assert not run.interventions and run.executed_cost == run.base_cost
    if run.ending == loop.GOAL:  # an optimal agent never gets cheaper by losing operators
        assert run.executed_cost >= run.base_cost
    report = check_report(build_online_report(parse(f"k={k},mode=online,threat={threat}"), run,
                                              [op.name for op in task.operators]))
    assert report["online"]["executed_cost"] == (run.executed_cost if run.ending == loop.GOAL else None)


@pytest.mark.parametrize("problem", ["p04.pddl", "p06.pddl", "p03-one-plane.pddl"])
@pytest.mark.parametrize("k", [1, 2, 3])
def test_an_informed_adversary_predicts_the_deterministic_agent_exactly(problem, k):
    """Its simulation of the agent's re-plan is the agent's own search, under the agent's own rule (it
    re-plans when its next operator is gone): each removal's predicted executed cost is reached, and
    after the last one it is the executed cost."""
    task, run = online(AIR_CARGO / problem, f"k={k},mode=online,keep=solvable")
    assert run.ending == loop.GOAL
    finite = [i.predicted_cost for i in run.interventions]
    assert all(p <= run.executed_cost for p in finite) and finite == sorted(finite)
    if run.interventions:
        assert finite[-1] == run.executed_cost > run.base_cost


def test_online_beats_the_offline_optimum_by_waiting_for_the_agent():
    """Roads: a-b-e costs 3; offline, two closed roads leave a-d-e (5, the exact optimum). Online, the
    adversary closes b-e when the truck is at b and c-e when it has turned to c: 9."""
    task, run = online(ROADS / "roads.pddl", "k=2,mode=online", domain=ROADS / "roads-domain.pddl")
    check_execution(task, run)
    assert (run.base_cost, run.executed_cost) == (3, 9)
    assert [i.step for i in run.interventions] == [1, 2]
    names = [op.name for op in task.operators]
    assert plan_text(run, names).splitlines()[-1] == "; cost = 9 (general cost)"


def test_keep_solvable_leaves_a_way_from_where_the_agent_stands():
    task, run = online(ROADS / "roads.pddl", "k=3,mode=online,keep=solvable", domain=ROADS / "roads-domain.pddl")
    assert run.ending == loop.GOAL and run.executed_cost == 9
    _, cut = online(ROADS / "roads.pddl", "k=3,mode=online", domain=ROADS / "roads-domain.pddl")
    assert cut.ending == loop.UNSOLVABLE_HERE and len(cut.interventions) == 3


def test_fact_units_close_roads_online():
    """unit=fact: closing (connected b e) takes every drive over it."""
    task, run = online(ROADS / "roads.pddl", "k=1,mode=online,unit=fact,surface=(connected * e)",
                       domain=ROADS / "roads-domain.pddl")
    check_execution(task, run)
    assert run.executed_cost == 4 and run.model.units[run.removed_units[0]].facts == ("(connected b e)",)


def test_the_step_limit_ends_the_run():
    task, run = online(AIR_CARGO / "p04.pddl", "k=0,mode=online,steps=2")
    assert run.ending == loop.STEP_LIMIT and len(run.trajectory) == 2


@pytest.mark.skipif(benchmarks_root() is None, reason="no shared benchmarks")
def test_predictions_hold_for_the_papers_agent_on_data_network():
    """data-network p02 with the paper's satisficing agent: a removal it was predicted to notice later
    (its next operator still there) must be simulated from where it will notice it."""
    problem = benchmarks_root() / "data-network-opt18-strips" / "p02.pddl"
    agent = ["--evaluator", "hff=ff()", "--evaluator", "hcea=cea()",
             "--search", "lazy_greedy([hff, hcea], preferred=[hff, hcea])"]
    task, run = online(problem, "k=2,mode=online,keep=solvable", domain=problem.parent / "domain.pddl", agent=agent)
    assert run.ending == loop.GOAL and run.interventions
    assert run.interventions[-1].predicted_cost == run.executed_cost
