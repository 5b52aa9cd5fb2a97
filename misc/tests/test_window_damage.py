"""select=damage (methods/window_damage.py): with every candidate re-planned it is bruteforce's greedy step;
with fewer it asks the planner `verify` at a time until a re-plan raises the cost; it never breaks keep=solvable."""

from __future__ import annotations

import copy
import math

import pytest

from adversarial_translate.adversary.attack import attack, parse
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from conftest import AIR_CARGO, DOMAIN, REPO, check_report, translate

DETOURS = REPO / "misc" / "tests" / "tasks" / "air-cargo-detours.pddl"


def attacked_optimum(task, spec: str) -> tuple[dict, float]:
    """The report of `spec` on a copy of `task` and the attacked task's optimal cost (inf: unsolvable)."""
    attacked = copy.deepcopy(task)
    report = check_report(attack(attacked, parse(spec), Budget(None), log=lambda line: None))
    oracle = Oracle(attacked, from_text("astar(lmcut())"), Budget(None), jobs=1)
    answer = oracle.solve()
    oracle.close()
    return report, math.inf if answer.unsolvable else answer.cost


@pytest.mark.parametrize("problem", [DETOURS, AIR_CARGO / "p02.pddl"], ids=["detours", "p02"])
@pytest.mark.parametrize("keep", ["keep=solvable", "keep=any"])
def test_verifying_every_candidate_is_bruteforces_first_step(problem, keep):
    """The same plan, the same candidates, each re-planned: the removal is as damaging as bruteforce's."""
    task = translate(DOMAIN, problem)
    _, brute = attacked_optimum(task, f"k=1,method=bruteforce,{keep}")
    report, damage = attacked_optimum(
        task, f"k=1,method=window,select=damage,cut=none,verify=1000,planner=astar(lmcut()),{keep}")
    assert damage == brute, report["removed"]
    assert report["damage"]["planner_calls"] <= 1 + report["damage"]["candidates"]
    assert report["damage"]["bounded"] == 0  # every re-plan finished (unsolvable ones too): none chosen by a bound


def test_a_re_plan_per_removal_when_each_first_one_raises_the_cost():
    """(Without alternatives, whose groups take re-plans of their own: test_window_alternatives.py.)"""
    task = translate(DOMAIN, DETOURS)
    report, cost = attacked_optimum(
        task, "k=2,method=window,select=damage,cut=none,verify=1,planner=astar(lmcut()),keep=solvable,alternatives=off")
    figures = report["damage"]
    assert len(report["removed"]) == 2 and figures["rounds"] == 2
    assert figures["planner_calls"] == 1 + 2 * 1  # the first plan, then one re-plan per removal
    assert math.isfinite(cost) and cost >= report["base_cost"]
    # each removal records the cost of the re-plan that chose it (optimal here), the last one the attacked
    # optimum; that re-plan is a plan of the attacked task, so it is the witness and no search is needed
    assert report["removals"][-1]["predicted_cost"] == cost
    assert report["witness_cost"] == cost
    assert figures["planner"]["planner_calls"] == figures["planner_calls"]


@pytest.mark.parametrize("problem", ["p02.pddl", "p04.pddl"])
def test_a_batch_that_raises_nothing_is_followed_by_the_next_until_none_is_left(problem):
    """On these tasks no single removal raises the optimum (bruteforce's k=1 leaves it): with verify=1,
    every candidate is re-planned or skipped because a re-plan as cheap avoids it, so the removal is
    no worse than bruteforce's; each skip is a planner call saved."""
    task = translate(DOMAIN, AIR_CARGO / problem)
    _, brute = attacked_optimum(task, "k=1,method=bruteforce,keep=solvable")
    report, cost = attacked_optimum(
        task, "k=1,method=window,select=damage,cut=none,verify=1,planner=astar(lmcut()),keep=solvable")
    figures = report["damage"]
    assert cost == brute == report["base_cost"]
    assert (figures["planner_calls"] - 1) + figures["skipped_by_plan"] == figures["candidates"]
    assert figures["skipped_by_plan"] > 0


def test_with_one_job_a_re_plan_skips_the_candidates_its_plan_avoids_in_the_same_block():
    """verify=3 re-plans go out `jobs` at a time: with one job, the plan of the first re-plan already skips
    a later candidate of its block that it avoids (it cannot cost more than that plan), with the same answer."""
    task = translate(DOMAIN, AIR_CARGO / "p02.pddl")
    spec = "k=1,method=window,select=damage,cut=none,verify=3,planner=astar(lmcut()),keep=solvable,jobs={}"
    one, one_cost = attacked_optimum(task, spec.format(1))
    three, three_cost = attacked_optimum(task, spec.format(3))
    assert one_cost == three_cost
    assert one["damage"]["skipped_by_plan"] > three["damage"]["skipped_by_plan"]
    assert one["damage"]["planner_calls"] < three["damage"]["planner_calls"]


def test_the_first_batch_that_raises_the_cost_ends_the_round():
    task = translate(DOMAIN, DETOURS)
    report, cost = attacked_optimum(
        task, "k=1,method=window,select=damage,cut=none,verify=1,planner=astar(lmcut()),keep=solvable")
    assert cost > report["base_cost"] and report["damage"]["planner_calls"] == 2


def test_the_prediction_planner(monkeypatch):
    """The planner keys (by default the race of lmcut, ipdb and blind), capped at 2 CPU seconds a call
    unless planner-time= is given; the agent's own search under threat=agent-heuristic, uncapped (its
    plans are the prediction)."""
    from adversarial_translate.adversary.oracle.session import PlanningSession

    caps, races = [], []
    real_init = PlanningSession.__init__

    def recording_init(self, *args, **kwargs):
        caps.append(kwargs.get("primary_cap"))
        races.append(bool(args[1].portfolio))  # the primary: the exact methods' race without planner keys
        real_init(self, *args, **kwargs)

    monkeypatch.setattr(PlanningSession, "__init__", recording_init)
    task = translate(DOMAIN, DETOURS)
    agent = ["--search", "astar(blind())"]
    for keys, expected, cap in (("", "astar(lmcut())", 2.0), (",planner-alias=lama-first", "lama-first", 2.0),
                                (",planner=astar(lmcut()),planner-time=5", "astar(lmcut())", None),
                                (",threat=agent-heuristic", "agent", None)):
        report = check_report(attack(copy.deepcopy(task), parse(f"k=1,method=window,select=damage,cut=none{keys}"),
                                     Budget(None), log=lambda line: None, agent_search=agent))
        assert report["damage"]["planner"]["planner_primary"] == expected, keys
        assert caps[-1] == cap and races[-1] == (keys == ""), keys


def test_a_relaxed_dead_end_is_taken_without_a_planner_call_unless_keep_solvable():
    """k=1 on p03-one-plane: a single operator cuts the goal off in the relaxation (the landmark cut finds it);
    keep=any takes it, proved by the relaxation; keep=solvable passes it over and stays solvable."""
    task = translate(DOMAIN, AIR_CARGO / "p03-one-plane.pddl")
    report, cost = attacked_optimum(task, "k=1,method=window,select=damage,cut=none")
    assert report["damage"]["relaxed_dead_ends"] > 0
    assert report["attacked_unsolvable"] is True and math.isinf(cost)
    assert report["damage"]["planner_calls"] == 0  # one relaxed plan names the candidates: no plan is needed
    report, cost = attacked_optimum(task, "k=1,method=window,select=damage,cut=none,keep=solvable")
    assert report["attacked_unsolvable"] is not True and math.isfinite(cost)
    assert report["witness_cost"] is not None


def test_it_builds_no_table_on_a_new_domain(tmp_path, monkeypatch):
    """Where no table is shipped or cached, select=damage ranks by relaxed damage alone and says so."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    task = translate(REPO / "misc" / "tests" / "tasks" / "roads-domain.pddl",
                     REPO / "misc" / "tests" / "tasks" / "roads.pddl")
    report, _ = attacked_optimum(task, "k=1,method=window,select=damage,cut=none,keep=solvable")
    assert report["table"] == "none"
    assert any("no shipped or cached table" in note for note in report["notes"])
    assert not any(tmp_path.rglob("*.json"))


def test_verify_0_asks_the_planner_once():
    """The estimate alone decides: one planner call (the predicted plan) for any budget."""
    task = translate(DOMAIN, DETOURS)
    report, cost = attacked_optimum(task, "k=2,method=window,select=damage,cut=none,verify=0,keep=solvable")
    assert report["damage"]["planner_calls"] == 1 and len(report["removed"]) == 2
    assert all(removal["predicted_cost"] is None for removal in report["removals"])
    assert math.isfinite(cost)


def test_a_known_plan_is_a_witness_only_if_it_avoids_every_removal():
    from adversarial_translate.adversary.core.method import AttackResult, Removal
    from adversarial_translate.adversary.witness import known_witness

    result = AttackResult(removals=[Removal(3, "op3")], plans=[((1, 2), 2.0), ((1, 3), 1.0), ((4, 5, 6), 3.0)])
    assert known_witness(result) == ((1, 2), 2.0)  # the cheapest plan, (1, 3), uses the removed operator 3
    result.removals.append(Removal(2, "op2"))
    assert known_witness(result) == ((4, 5, 6), 3.0)
    result.removals.append(Removal(4, "op4"))
    assert known_witness(result) is None  # the witness search of witness.py then looks for one


def test_the_primary_cap_hands_over_to_the_fallback():
    """A primary planner that cannot answer within primary_cap gives way to the fallback for good."""
    from adversarial_translate.adversary.oracle.session import PlanningSession

    task = translate(DOMAIN, AIR_CARGO / "p06.pddl")
    session = PlanningSession(task, from_text("astar(blind())"), from_text("lama-first"), Budget(None),
                              jobs=1, primary_cap=0.001)
    try:
        answer = session.plan()
        assert answer.solved and session.fallback_used and session.oracle.planner.name == "lama-first"
        assert session.fallback_reason in ("astar(blind()): timeout", "astar(blind()): skipped")
    finally:
        session.close()


def test_when_no_re_plan_answers_the_estimate_decides(monkeypatch):
    """keep=any: the best-ranked goes without a re-plan. keep=solvable: only with a plan of the fallback
    without it (which the next round re-plans from), and with none the rest of the budget is kept."""
    from adversarial_translate.adversary.oracle.fd_search import TIMEOUT, PlanResult
    from adversarial_translate.adversary.oracle.session import PlanningSession

    monkeypatch.setattr(PlanningSession, "plan_many", lambda self, sets, h2=False: [PlanResult(TIMEOUT) for _ in sets])
    task = translate(DOMAIN, DETOURS)
    report, cost = attacked_optimum(task, "k=2,method=window,select=damage,cut=none,keep=any")
    assert report["damage"]["unverified"] == 2 and len(report["removed"]) == 2
    assert all(removal["predicted_cost"] is None for removal in report["removals"])
    report, cost = attacked_optimum(task, "k=2,method=window,select=damage,cut=none,keep=solvable")
    figures = report["damage"]
    assert figures["unverified"] == 2 and len(report["removed"]) == 2
    assert math.isfinite(cost) and report["witness_cost"] >= cost  # the last fallback plan: a plan without both
    assert not any("undid" in note for note in report["notes"])
    monkeypatch.setattr(PlanningSession, "plan_fallback", lambda self, removed, cpu_limit=None: PlanResult(TIMEOUT))
    report, cost = attacked_optimum(task, "k=2,method=window,select=damage,cut=none,keep=solvable")
    assert report["removed"] == [] and cost == report["base_cost"]
    assert any("the rest of the budget is kept" in note for note in report["notes"])


def test_an_unsolvable_candidate_is_not_the_estimates_pick_when_the_others_give_no_answer(monkeypatch):
    """keep=solvable: the best-ranked re-plan proves no plan is left, the others time out; the estimate then
    picks the best-ranked that is still allowed, not the forbidden one."""
    from adversarial_translate.adversary.oracle.fd_search import TIMEOUT, UNSOLVABLE, PlanResult
    from adversarial_translate.adversary.oracle.session import PlanningSession

    calls = []

    def forbidden_first(self, sets, h2=False):
        calls.append(list(sets))
        return [PlanResult(UNSOLVABLE if len(calls) == 1 and i == 0 else TIMEOUT) for i in range(len(sets))]

    monkeypatch.setattr(PlanningSession, "plan_many", forbidden_first)
    task = translate(DOMAIN, DETOURS)
    index = {op.name: i for i, op in enumerate(task.operators)}
    report, _ = attacked_optimum(task, "k=1,method=window,select=damage,cut=none,keep=solvable,verify=2")
    assert report["damage"]["unverified"] == 1
    assert {index[name] for name in report["removed"]} == set(calls[0][1]) != set(calls[0][0])


def test_under_keep_solvable_units_that_leave_no_plan_are_passed_over(monkeypatch):
    """The first re-plans all say "no plan": those units are excluded, and the next best are tried."""
    from adversarial_translate.adversary.oracle.fd_search import UNSOLVABLE, PlanResult
    from adversarial_translate.adversary.oracle.session import PlanningSession

    real, calls = PlanningSession.plan_many, []

    def first_unsolvable(self, sets, h2=False):
        calls.append(len(sets))
        return [PlanResult(UNSOLVABLE) for _ in sets] if len(calls) == 1 else real(self, sets)

    monkeypatch.setattr(PlanningSession, "plan_many", first_unsolvable)
    task = translate(DOMAIN, DETOURS)
    report, cost = attacked_optimum(task, "k=1,method=window,select=damage,cut=none,keep=solvable,verify=2")
    assert calls[0] == 2 and len(calls) == 2 and len(report["removed"]) == 1 and math.isfinite(cost)
    assert report["removals"][0]["predicted_cost"] is not None


def test_a_bounded_re_plan_wins_when_its_bound_reaches_the_dearest_finished_one():
    """An A* cut off at f-layer b has optimum >= b: it beats finished re-plans below b, and ties too
    (A* had found no plan at b yet); an unsolvable re-plan is forbidden under keep=solvable."""
    from adversarial_translate.adversary.methods.window_damage import Candidate, _dearest
    from adversarial_translate.adversary.oracle.fd_search import SOLVED, TIMEOUT, UNSOLVABLE, PlanResult

    trial = [Candidate(0, 0, 0, -step, step) for step in range(4)]
    finished = [PlanResult(SOLVED, cost=12.0), PlanResult(SOLVED, cost=13.0)]
    assert _dearest(trial, [PlanResult(TIMEOUT, lower_bound=13.0), *finished], True)[0].unit == 0
    assert _dearest(trial, [PlanResult(TIMEOUT, lower_bound=12.5), *finished], True)[0].unit == 2
    assert _dearest(trial, [PlanResult(TIMEOUT), *finished], True)[0].unit == 2  # no bound: no claim
    assert _dearest(trial, [PlanResult(UNSOLVABLE), *finished], True)[0].unit == 2
    assert _dearest(trial, [PlanResult(UNSOLVABLE), *finished], False)[0].unit == 0
    assert _dearest(trial, [PlanResult(TIMEOUT), PlanResult(TIMEOUT)], True) is None


def test_a_removal_chosen_by_its_bound_leaves_a_solvable_task_and_says_so(monkeypatch):
    """The best-ranked re-plan is cut off (as A* is when its cap ends it) with a bound tied with the
    dearest finished one: it is removed, lama-first's plan of the attacked task is the witness, and
    the report says why."""
    from adversarial_translate.adversary.oracle.fd_search import TIMEOUT, PlanResult
    from adversarial_translate.adversary.oracle.session import PlanningSession

    real = PlanningSession.plan_many
    first_trial: list = []

    def cut_off_first(self, sets, h2=False):
        answers = real(self, sets)
        if not first_trial:
            first_trial.extend(sets)
            dearest = max(a.cost for a in answers if a.solved)
            answers[0] = PlanResult(TIMEOUT, lower_bound=dearest)
        return answers

    monkeypatch.setattr(PlanningSession, "plan_many", cut_off_first)
    task = translate(DOMAIN, DETOURS)
    report, cost = attacked_optimum(task, "k=1,method=window,select=damage,cut=none,keep=solvable,jobs=1")
    removed = {task.operators[i].name for i in first_trial[0]}
    assert report["damage"]["bounded"] == 1 and set(report["removed"]) == removed
    assert "optimum at least" in report["removals"][0]["reason"]
    assert report["witness_cost"] is not None and math.isfinite(cost)


def test_an_unsolvable_re_plan_is_not_counted_as_bounded(monkeypatch):
    """keep=any: a re-plan proving the task unsolvable wins and is reported as such, not as a bound."""
    from adversarial_translate.adversary.oracle.fd_search import UNSOLVABLE, PlanResult
    from adversarial_translate.adversary.oracle.session import PlanningSession

    real = PlanningSession.plan_many
    monkeypatch.setattr(PlanningSession, "plan_many",
                        lambda self, sets, h2=False: [PlanResult(UNSOLVABLE), *real(self, sets[1:])])
    task = translate(DOMAIN, DETOURS)
    report = check_report(attack(copy.deepcopy(task), parse("k=1,method=window,select=damage,cut=none,jobs=1"),
                                 Budget(None), log=lambda line: None))
    assert report["damage"]["bounded"] == 0 and report["removals"][0]["makes_unsolvable"] is True


def test_threat_auto_predicts_with_a_satisficing_agents_own_search(monkeypatch):
    """threat=auto: a satisficing agent's own search predicts its plans (capped at AGENT_CAP_S CPU
    seconds a call, then lama-first); an optimal agent's plans are the race's; threat=blackbox never
    asks the agent; an agent that does not answer the unattacked task within the cap leaves it to the race."""
    from adversarial_translate.adversary.methods import window_prediction
    from adversarial_translate.adversary.oracle.session import PlanningSession

    caps = []
    real_init = PlanningSession.__init__

    def recording_init(self, *args, **kwargs):
        caps.append(kwargs.get("primary_cap"))
        real_init(self, *args, **kwargs)

    monkeypatch.setattr(PlanningSession, "__init__", recording_init)
    task = translate(DOMAIN, DETOURS)
    greedy = ["--evaluator", "hff=ff()", "--search", "lazy_greedy([hff], preferred=[hff])"]
    for agent, keys, primary, threat in ((greedy, "", "agent", "agent-heuristic"),
                                         (greedy, ",threat=blackbox", "astar(lmcut())", "blackbox"),
                                         (["--search", "astar(lmcut())"], "", "astar(lmcut())", "blackbox")):
        report = check_report(attack(copy.deepcopy(task), parse(f"k=1,method=window,select=damage,cut=none,"
                                                                f"keep=solvable{keys}"),
                                     Budget(None), log=lambda line: None, agent_search=agent))
        assert report["damage"]["planner"]["planner_primary"] == primary, (agent, keys)
        assert report["threat"] == threat and report["removed"], (agent, keys)
        assert caps[-1] == (window_prediction.AGENT_CAP_S if primary == "agent" else 2.0)
    monkeypatch.setattr(window_prediction, "AGENT_CAP_S", 0.001)
    slow = ["--search", "eager_greedy([blind()])"]
    lines = []
    report = check_report(attack(translate(DOMAIN, AIR_CARGO / "p06.pddl"),
                                 parse("k=1,method=window,select=damage,cut=none,keep=solvable"),
                                 Budget(None), log=lines.append, agent_search=slow))
    assert report["damage"]["planner"]["planner_primary"] == "astar(lmcut())" and report["threat"] == "blackbox"
    assert any("the agent's search gave no answer" in line for line in lines)


def test_a_round_whose_re_plans_are_all_cheaper_keeps_the_budget(monkeypatch):
    """A satisficing prediction can re-plan cheaper than the plan it re-plans; removing the dearest of
    such re-plans would help the agent by the prediction's own account, so the attack stops there."""
    from dataclasses import replace

    from adversarial_translate.adversary.oracle.session import PlanningSession

    real = PlanningSession.plan_many
    monkeypatch.setattr(PlanningSession, "plan_many",
                        lambda self, sets, h2=False: [replace(r, cost=1.0) if r.solved else r for r in real(self, sets)])
    task = translate(DOMAIN, DETOURS)
    report, cost = attacked_optimum(
        task, "k=2,method=window,select=damage,cut=none,verify=1,planner=astar(lmcut()),keep=solvable")
    assert report["removed"] == [] and report["damage"]["lowered"] == 1
    assert any("cheaper than the predicted plan" in note for note in report["notes"])
    assert cost == report["base_cost"]


def test_a_bounded_pick_without_a_plan_gives_way_to_the_next_dearest_answer_in_hand():
    """The dearest re-plan known only by its bound (120) leaves no plan (the fallback proves it unsolvable,
    forbidden under keep=solvable): the next dearest that raises the cost (90, a finished re-plan) is taken
    at once, with one fallback call and no new re-plan; where nothing left raises the cost, None."""
    from types import SimpleNamespace

    from adversarial_translate.adversary.methods import window_damage as wd
    from adversarial_translate.adversary.oracle.fd_search import SOLVED, TIMEOUT, UNSOLVABLE, PlanResult

    units = [SimpleNamespace(operators=frozenset([op])) for op in range(3)]
    context = SimpleNamespace(model=SimpleNamespace(units=units, keep_solvable=True))
    asked = []

    def plan_fallback(removed, cpu_limit=None):
        asked.append((removed, cpu_limit))
        return PlanResult(UNSOLVABLE)

    session = SimpleNamespace(plan_fallback=plan_fallback)
    result = SimpleNamespace(remember=lambda answer: None)
    trial = [wd.Candidate(1, 0, 0, 0, unit) for unit in range(3)]
    answers = [PlanResult(SOLVED, 80, (5,)), PlanResult(TIMEOUT, lower_bound=120), PlanResult(SOLVED, 90, (6,))]
    base = PlanResult(SOLVED, 70, (0, 1, 2))
    excluded: set[int] = set()
    figures = {"planner_calls": 0}
    picked = wd._dearest(trial, answers, True)
    settled = wd._settled(context, session, result, frozenset(), base, trial, answers, picked, excluded, figures)
    assert settled is not None
    pick, answer, follow = settled
    assert (pick.unit, answer.cost, follow.cost) == (2, 90, 90)
    assert excluded == {1} and asked == [(frozenset([1]), wd.FALLBACK_CAP_S)] and figures["planner_calls"] == 1
    higher = PlanResult(SOLVED, 95, (0, 1, 2))  # the answers left raise nothing over this plan
    excluded.clear()
    assert wd._settled(context, session, result, frozenset(), higher, trial, answers, picked, excluded,
                       {"planner_calls": 0}) is None


@pytest.mark.parametrize("optimal", [True, False])
def test_a_satisficing_prediction_goes_on_re_planning_while_a_block_finds_a_dearer_removal(optimal):
    """Blocks of verify=3 re-plans of a plan costing 70 (two jobs): 75, 80 and 78 raise the cost; 90, 60
    and 65 raise it further; 66, 70 and 71 do not. An optimal prediction plays one block after the first
    that raises the cost (data-network p01 k=1: 107 in the first, 109, the optimum, in the next); a
    satisficing one goes on while a block beats the dearest before it (the paper's agent on barman
    p435-3, k=1: the first block's dearest gave 71, the second block's 81)."""
    from types import SimpleNamespace

    from adversarial_translate.adversary.methods import window_damage as wd
    from adversarial_translate.adversary.oracle.fd_search import SOLVED, PlanResult

    costs = [75, 80, 78, 90, 60, 65, 66, 70, 71, 99]
    units = [SimpleNamespace(operators=frozenset([op])) for op in range(len(costs))]
    context = SimpleNamespace(model=SimpleNamespace(units=units, keep_solvable=True),
                              budget=Budget(None))
    asked = []

    def plan_many(sets, h2=False):
        asked.extend(next(iter(s)) for s in sets)
        return [PlanResult(SOLVED, costs[next(iter(s))], tuple(range(len(costs)))) for s in sets]  # avoids none

    session = SimpleNamespace(plan_many=plan_many,
                              oracle=SimpleNamespace(jobs=2, planner=SimpleNamespace(optimal=optimal)))
    result = SimpleNamespace(remember=lambda answer: None)
    ranked = [wd.Candidate(1, 0, 0, 0, unit) for unit in range(len(costs))]
    base = PlanResult(SOLVED, 70, tuple(range(len(costs))))
    figures = {"planner_calls": 0, "skipped_by_plan": 0}
    trial, answers, picked = wd._verified(context, session, result, frozenset(), base, ranked, 3, [], set(), figures)
    assert asked == (list(range(6)) if optimal else list(range(9)))
    assert picked[1].cost == 90
