"""planner=auto (oracle/portfolio.py): the race answers with the optimum every candidate would give,
the oracle keeps the winner, and a plain planner is called as before."""

from __future__ import annotations

import pytest

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle import planner_check, processes
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text, optimal_planner, portfolio_searches
from adversarial_translate.adversary.oracle.portfolio import race, replace_after_memory
from conftest import AIR_CARGO, DOMAIN, translate


def test_auto_is_the_portfolio_and_an_optimal_search():
    auto = optimal_planner("auto")
    assert auto.optimal and [c.name for c in auto.portfolio] == list(portfolio_searches())
    assert optimal_planner(None).portfolio  # the default of the exact methods
    assert not optimal_planner("astar(lmcut())").portfolio


def test_fd_accepts_every_candidate():
    """auto's candidates are not checked at run time (optimal_planner): FD's search binary accepts each."""
    for candidate in optimal_planner("auto").portfolio:
        if not candidate.command:  # the symbolic search is ours, not FD's
            assert planner_check.rejection(candidate.search_args) is None, candidate.name


def test_race_gives_the_optimum_and_keeps_the_winner():
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    reference = Oracle(task, from_text("astar(lmcut())"), Budget(120), jobs=1)
    oracle = Oracle(task, optimal_planner("auto"), Budget(120), jobs=1)
    try:
        expected = reference.solve(frozenset())
        result = race(oracle, frozenset())
        assert result.solved and result.cost == expected.cost
        assert oracle.planner.name in portfolio_searches() and not oracle.planner.portfolio
        removed = frozenset(expected.plan[:1])
        assert oracle.solve(removed).cost == reference.solve(removed).cost  # later questions: the winner
    finally:
        oracle.close()
        reference.close()


def test_race_without_a_portfolio_is_one_call():
    task = translate(DOMAIN, AIR_CARGO / "p02.pddl")
    oracle = Oracle(task, from_text("astar(blind())"), Budget(60), jobs=1)
    try:
        assert race(oracle).solved and oracle.stats.calls == 1
    finally:
        oracle.close()


def test_a_cancelled_call_stops_at_once_and_leaves_no_process():
    import threading
    import time
    from test_h2 import follower_task
    task = follower_task("prob04.pddl")  # blind search would run for minutes (unsolvable, large)
    oracle = Oracle(task, from_text("astar(blind())"), Budget(120), jobs=1)
    cancel = threading.Event()
    threading.Timer(0.3, cancel.set).start()
    start = time.monotonic()
    try:
        result = oracle.solve(frozenset(), cancel=cancel)
    finally:
        oracle.close()
    assert result.status == "skipped" and time.monotonic() - start < 3
    from adversarial_translate.adversary.oracle import fd_search
    assert not processes.LIVE.processes


def test_cancellable_calls_side_by_side_all_get_their_whole_input():
    """communicate() sends stdin only in its first call: polling it with short timeouts (an earlier
    way to look at `cancel`) left FD waiting for the rest of a large task, and the race hung."""
    import threading
    from test_h2 import follower_task
    task = follower_task("prob02.pddl")
    oracle = Oracle(task, from_text("astar(ipdb())"), Budget(120), jobs=1)
    statuses = []
    try:
        for _ in range(3):
            cancel = threading.Event()  # never set
            threads = [threading.Thread(target=lambda: statuses.append(oracle.solve(frozenset(), planner=planner,
                                                                                      cancel=cancel).status))
                       for planner in (from_text("astar(ipdb())"), from_text("astar(lmcut())"),
                                       from_text("astar(hmax())"))]
            for thread in threads:
                thread.start()
            for thread in threads:
                thread.join()
            oracle._cache.clear()
    finally:
        oracle.close()
    assert statuses == ["solved"] * 9


def test_a_long_race_leaves_the_first_candidate_alone(monkeypatch):
    """When the other candidates' windows close, lmcut goes on alone: three searches side by side
    would burn the time limit (CPU time, as FD counts it) three times as fast."""
    from adversarial_translate.adversary.oracle import portfolio
    result, oracle = race_on_a_follower(monkeypatch, WINDOWS={name: (0.0, 0.0) for name in portfolio.WINDOWS})
    assert result.solved and oracle.planner.name == "astar(lmcut())"


def race_on_a_follower(monkeypatch, **settings):
    """The race on nomystery prob02's follower task with portfolio.py's `settings` changed: its answer
    and the (closed) oracle."""
    from adversarial_translate.adversary.oracle import portfolio
    from test_h2 import follower_task
    for name, value in settings.items():
        monkeypatch.setattr(portfolio, name, value)
    oracle = Oracle(follower_task("prob02.pddl"), optimal_planner("auto"), Budget(120), jobs=1)
    try:
        return race(oracle), oracle
    finally:
        oracle.close()


def test_a_late_starter_does_not_start_once_the_race_is_over():
    import threading
    import time
    from adversarial_translate.adversary.oracle import portfolio
    stop = processes.CallStop()
    threading.Timer(0.2, stop.set).start()
    started = time.monotonic()
    result = portfolio._after(30.0, stop, "symbolic()", lambda: (_ for _ in ()).throw(AssertionError("started")))
    assert result.status == "skipped" and time.monotonic() - started < 5
    assert portfolio._after(0.0, processes.CallStop(), "x", lambda: "called") == "called"
    assert "symbolic()" in portfolio.STARTS  # it starts late: where FD's searches answer at once, it never runs


def test_a_winner_out_of_memory_on_a_later_question_is_replaced_by_a_new_race(monkeypatch):
    """Blind A* wins nomystery-tc8 prob17's first question and fills 4 GB on its third: the question is
    raced again among the others, and their winner serves the rest (here blind's memory is made to fail)."""
    from adversarial_translate.adversary.oracle.fd_search import MEMORY, PlanResult
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    reference = Oracle(task, from_text("astar(lmcut())"), Budget(120), jobs=1)
    oracle = Oracle(task, optimal_planner("auto"), Budget(120), jobs=1)
    run = Oracle._run

    def blind_fills_memory(self, removed, bound, limit, planner, *rest):
        if planner.name == "astar(blind())" and removed:
            return PlanResult(MEMORY, planner=planner.name, message="exit code 22")
        return run(self, removed, bound, limit, planner, *rest)

    monkeypatch.setattr(Oracle, "_run", blind_fills_memory)
    try:
        blind = next(c for c in oracle.portfolio if c.name == "astar(blind())")
        oracle.switch_planner(blind)  # as if blind had won the first question
        oracle.on_memory = replace_after_memory
        assert oracle.solve().solved  # the unattacked task: blind answers
        removed = frozenset(reference.solve().plan[:1])
        result = oracle.solve(removed)
        assert result.solved and result.cost == reference.solve(removed).cost
        assert oracle.planner.name != blind.name and oracle.failed == {blind.name}
        assert oracle.solve(frozenset(reference.solve().plan[1:2])).planner == oracle.planner.name
    finally:
        oracle.close()
        reference.close()


def test_a_probe_the_winner_times_out_on_is_raced_among_the_others(monkeypatch):
    """ipdb wins hiking ptesting-2-2-3's first question and then times out on the frontier's bounded probe,
    which blind and lmcut answer at once: the probe is raced among the others, whose winner goes on
    (here ipdb's bounded searches are made to time out). The frontier is the one lmcut alone finds."""
    from adversarial_translate.adversary.oracle.fd_search import TIMEOUT, PlanResult
    from adversarial_translate.adversary.relaxed.frontier import frontier
    from adversarial_translate.adversary.relaxed.interdiction import InterdictionSolver
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    reference = Oracle(task, from_text("astar(lmcut())"), Budget(120), jobs=1)
    oracle = Oracle(task, optimal_planner("auto"), Budget(120), jobs=1)
    run, probes = Oracle._run, []

    def ipdb_slow_on_bounds(self, removed, bound, limit, planner, *rest):
        if planner.name == "astar(ipdb())" and bound is not None:
            probes.append(bound)
            return PlanResult(TIMEOUT, planner=planner.name, message="made to time out")
        return run(self, removed, bound, limit, planner, *rest)

    monkeypatch.setattr(Oracle, "_run", ipdb_slow_on_bounds)
    try:
        oracle.switch_planner(next(c for c in oracle.portfolio if c.name == "astar(ipdb())"))  # as if it had won
        found = frontier(InterdictionSolver(oracle), 2)
        expected = frontier(InterdictionSolver(reference), 2)
        assert probes and oracle.planner.name != "astar(ipdb())"
        assert found.complete and found.points == expected.points
    finally:
        oracle.close()
        reference.close()


def test_a_second_race_takes_at_most_a_tenth_of_the_time_left_and_keeps_the_winner_when_no_one_answers(monkeypatch):
    from adversarial_translate.adversary.oracle import portfolio
    from adversarial_translate.adversary.oracle.fd_search import TIMEOUT, PlanResult
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    oracle = Oracle(task, optimal_planner("auto"), Budget(20), jobs=1)
    limits = []

    def nobody_answers(oracle, removed, bound=None, time_limit=None, candidates=None, **rest):
        limits.append((time_limit, [c.name for c in candidates]))
        oracle.switch_planner(candidates[0])  # as race() does when no one answers
        return PlanResult(TIMEOUT, planner=candidates[0].name)

    monkeypatch.setattr(portfolio, "race", nobody_answers)
    try:
        ipdb = next(c for c in oracle.portfolio if c.name == "astar(ipdb())")
        oracle.switch_planner(ipdb)
        timed_out = PlanResult(TIMEOUT, planner=ipdb.name, lower_bound=12.0)
        assert portfolio.race_again(oracle, frozenset({0}), 13.0, 50.0, timed_out) is timed_out
        (limit, names), = limits
        assert limit <= 2.0 and "astar(ipdb())" not in names and oracle.planner is ipdb
        solved = PlanResult("solved", cost=12.0, planner=ipdb.name)
        assert portfolio.race_again(oracle, frozenset({0}), 13.0, 50.0, solved) is solved and len(limits) == 1
    finally:
        oracle.close()


def test_a_call_that_outgrows_its_memory_window_answers_out_of_memory():
    """FD's search and a symbolic server alike: over the window, the call ends and says "out of memory"
    (no process left), while the same call without a window answers."""
    from test_h2 import follower_task
    task = follower_task("prob02.pddl")
    oracle = Oracle(task, from_text("astar(lmcut())"), Budget(120), jobs=1)
    try:
        for planner in ("astar(blind())", "symbolic()"):
            small = oracle.solve(frozenset(), planner=from_text(planner), cancel=processes.CallStop(memory_mb=1.0))
            assert small.status == "out-of-memory", planner
            assert not processes.LIVE.processes
        assert oracle.solve(frozenset(), planner=from_text("astar(blind())"), cancel=processes.CallStop()).solved
    finally:
        oracle.close()


@pytest.mark.parametrize("window", ["own", "shared"])
def test_a_candidate_over_its_memory_window_leaves_the_race(monkeypatch, window):
    """Racers but the first stop once they outgrow their own window or the one they share (here 1 MB):
    lmcut, the first, has none and answers."""
    from adversarial_translate.adversary.oracle import portfolio
    small = ({"MEMORY_WINDOWS": {name: 1.0 for name in portfolio_searches()}} if window == "own"
             else {"RACE_MEMORY_MB": 1.0})
    result, oracle = race_on_a_follower(monkeypatch, STARTS={}, **small)
    assert result.solved and oracle.planner.name == "astar(lmcut())"
    assert oracle.stats.by_status.get("out-of-memory", 0) == len(portfolio_searches()) - 1


def test_blind_is_the_race_candidate_listed_last():
    """The candidates started together rank by list order in the shared memory window, the last stopping first:
    that is blind, which wins only where it answers at once (within 20 MB where it won)."""
    names = portfolio_searches()
    assert names[0] == "astar(lmcut())" and names[-1] == "astar(blind())"


def test_over_the_shared_window_the_candidate_that_started_last_stops():
    """Two candidates fit the window alone but not together: the later one (higher rank) is the one to
    stop, whichever reports first; once it has left, the earlier one may hold the whole window."""
    shared = processes.SharedWindow(100.0)
    assert not shared.over(1, 60.0)
    assert shared.over(2, 60.0)  # 120 together: rank 2 started last, and it leaves at once
    assert not shared.over(1, 61.0) and not shared.over(1, 99.0)
    shared.release(2)
    assert not shared.over(1, 99.0) and shared.over(1, 101.0)  # alone, over the window
    stop = processes.CallStop(shared=shared, rank=3)
    stop.release()  # a call that never reported leaves nothing behind
    assert not shared.over(1, 99.0)


class _TimedOracle:
    """A stand-in oracle whose candidates answer the optimum after fixed seconds (unless stopped first)."""

    def __init__(self, seconds: dict[str, float]) -> None:
        from adversarial_translate.adversary.core.budget import Budget
        self.planner = optimal_planner("auto")
        self.budget = Budget(60)
        self.seconds = seconds

    def solve(self, removed, bound, time_limit, planner, stop, initial, cpu_limit):
        from adversarial_translate.adversary.oracle.fd_search import PlanResult
        seconds = self.seconds.get(planner.name, 30.0)
        if stop.wait(abs(seconds)):
            return PlanResult("skipped", planner=planner.name)
        if seconds < 0:  # a negative time: it runs out of memory then
            return PlanResult("out-of-memory", planner=planner.name)
        return PlanResult("solved", cost=4.0, planner=planner.name)

    def switch_planner(self, planner) -> None:
        self.planner = planner


@pytest.mark.parametrize("ipdb_s, expected", [(0.38, "astar(ipdb())"), (3.0, "astar(blind())")])
def test_blind_answering_first_waits_a_moment_for_an_informed_search(monkeypatch, ipdb_s, expected):
    """On nomystery-tc8 prob17 blind and ipdb answer the first question 0.1 s apart, and blind is the worse judge
    of the questions after it: an informed answer that follows within half the race's time so far wins (here
    0.08 s after blind's at 0.3 s, inside the 0.15 s grace; 2.7 s after is not)."""
    from adversarial_translate.adversary.oracle import portfolio
    monkeypatch.setattr(portfolio, "STARTS", {})
    oracle = _TimedOracle({"astar(blind())": 0.3, "astar(ipdb())": ipdb_s})
    result = portfolio.race(oracle)
    assert result.solved and oracle.planner.name == expected


@pytest.mark.parametrize("cores, expected", [(1, "astar(ipdb())"), (2, "astar(lmcut())")])
def test_on_one_core_lmcut_starts_later(monkeypatch, cores, expected):
    """On one core every candidate that loses costs the winner its share, and lmcut, the slowest where it loses,
    starts after ONE_CORE_STARTS: here ipdb answers at 0.3 s, before lmcut has started (it would answer 0.1 s
    after its start); with two cores lmcut starts at once and answers first."""
    from adversarial_translate.adversary.oracle import portfolio
    monkeypatch.setattr(portfolio, "STARTS", {})
    monkeypatch.setattr(portfolio, "ONE_CORE_STARTS", {"astar(lmcut())": (1.0, 1.0)})
    monkeypatch.setattr(portfolio, "available_cores", lambda: cores)
    oracle = _TimedOracle({"astar(lmcut())": 0.1, "astar(ipdb())": 0.3})
    result = portfolio.race(oracle)
    assert result.solved and oracle.planner.name == expected


def test_a_late_start_on_one_core_needs_another_candidate_starting_at_once():
    """Raced again among the others (race_again, replace_after_memory), lmcut alone starts at once."""
    from adversarial_translate.adversary.oracle import portfolio
    lmcut, ipdb = from_text("astar(lmcut())"), from_text("astar(ipdb())")
    delays, late = portfolio._delays([lmcut, ipdb], 300.0, 1)
    assert late == {"astar(lmcut())"} and delays["astar(lmcut())"] > 0
    assert portfolio._delays([lmcut, ipdb], 300.0, 2) == ({"astar(ipdb())": portfolio._seconds(
        portfolio.STARTS["astar(ipdb())"], 300.0)}, set())
    assert portfolio._delays([lmcut], 300.0, 1) == ({}, set())


def test_on_one_core_lmcut_starts_once_one_other_candidate_is_left(monkeypatch):
    """Where the others leave the race early (nomystery prob06: the symbolic search out of memory, blind at its
    window), lmcut starts then and not at its latest start (30 s here)."""
    import time
    from adversarial_translate.adversary.oracle import portfolio
    monkeypatch.setattr(portfolio, "STARTS", {})
    monkeypatch.setattr(portfolio, "ONE_CORE_STARTS", {"astar(lmcut())": (30.0, 1.0)})
    monkeypatch.setattr(portfolio, "available_cores", lambda: 1)
    oracle = _TimedOracle({"astar(lmcut())": 0.2, "astar(ipdb())": 20.0, "symbolic()": -0.1, "astar(blind())": -0.1})
    started = time.monotonic()
    result = portfolio.race(oracle)
    assert result.solved and oracle.planner.name == "astar(lmcut())" and time.monotonic() - started < 5
