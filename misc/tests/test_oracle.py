from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import BOUND, SOLVED, UNSOLVABLE, Oracle, parse_plan
from adversarial_translate.adversary.oracle.planner_config import from_text


def make_oracle(task, jobs=2):
    return Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=jobs)


def test_optimal_cost_and_plan_of_the_paper_task(translated):
    task = translated("p02.pddl")
    oracle = make_oracle(task)
    result = oracle.solve()
    assert result.status == SOLVED and result.cost == 6 and len(result.plan) == 6
    names = [task.operators[i].name for i in result.plan]
    assert any(name.startswith("(fly") for name in names)


def test_removing_both_loads_of_the_first_planes_costs_two_more(translated):
    task = translated("p02.pddl")
    index = {op.name: i for i, op in enumerate(task.operators)}
    removed = {index["(load c1 p1 sfo)"], index["(load c2 p2 jfk)"]}
    result = make_oracle(task).solve(removed)
    assert result.cost == 8
    assert not removed & set(result.plan)


def test_bound_is_exclusive_and_answers_are_cached(translated):
    oracle = make_oracle(translated("p02.pddl"))
    assert oracle.solve(bound=6).status == BOUND
    assert oracle.solve(bound=7).status == SOLVED
    calls = oracle.stats.calls
    oracle.solve(bound=6)
    assert oracle.stats.calls == calls and oracle.stats.cache_hits == 1


def test_parallel_answers_match_serial_ones(translated):
    task = translated("p03-one-plane.pddl")
    base = make_oracle(task).solve()
    sets = [frozenset([i]) for i in base.plan]
    parallel = make_oracle(task, jobs=2).solve_many(sets)
    serial = make_oracle(task, jobs=1).solve_many(sets)
    assert [(r.status, r.cost) for r in parallel] == [(r.status, r.cost) for r in serial]
    assert any(r.status == UNSOLVABLE for r in parallel)


def test_parse_plan_prefers_operators_not_removed():
    plan, cost = parse_plan("(a x)\n(b y)\n; cost = 2 (unit cost)\n", {"(a x)": [0, 3], "(b y)": [1]}, {0})
    assert plan == (3, 1) and cost == 2


def test_a_cpu_limit_ends_a_call_that_has_no_wall_clock_limit():
    """cpu_limit (RLIMIT_CPU on the child) stops a blind search the task is too large for: status
    timeout, after about a CPU second, whatever else runs on the machine; the last f-layer A* reached
    is a lower bound on the optimum (17, as lmcut proves)."""
    from adversarial_translate.adversary.oracle.fd_search import TIMEOUT
    from conftest import AIR_CARGO, DOMAIN, translate

    oracle = Oracle(translate(DOMAIN, AIR_CARGO / "p06.pddl"), from_text("astar(blind())"), Budget(None), jobs=1)
    try:
        answer = oracle.solve(cpu_limit=1)
        assert answer.status == TIMEOUT and answer.time_s >= 0.9
        assert answer.lower_bound is not None and 0 < answer.lower_bound <= 17
        walled = oracle.solve(time_limit=0.5)  # cut off by the wall clock: the bound is read all the same
        assert walled.status == TIMEOUT and walled.lower_bound is not None and walled.lower_bound <= 17
    finally:
        oracle.close()


def test_only_an_optimal_search_reports_a_lower_bound():
    from adversarial_translate.adversary.oracle.fd_search import _f_layer

    log = "[t=0.01s, 10552 KB] f = 15, 1 evaluated, 0 expanded\n[t=0.02s, 10552 KB] f = 16, 260 evaluated\n"
    assert _f_layer(log) == 16 and _f_layer("Solution found!") is None
    from conftest import AIR_CARGO, DOMAIN, translate

    oracle = Oracle(translate(DOMAIN, AIR_CARGO / "p06.pddl"), from_text("lazy_greedy([goalcount()])"),
                    Budget(None), jobs=1)
    try:
        answer = oracle.solve(time_limit=0.001)
        assert not answer.solved and answer.lower_bound is None
    finally:
        oracle.close()


def test_a_wall_clock_cap_gives_the_call_a_cpu_backstop_for_when_the_parent_dies(translated, monkeypatch):
    """A call with only a wall-clock cap gets RLIMIT_CPU a margin past it: a one-threaded search never
    reaches that first, but a call outliving a killed parent (no signal handler to end it) stops there."""
    from adversarial_translate.adversary.oracle import fd_search, processes

    seen = []
    monkeypatch.setattr(processes, "limit_cpu", lambda process, seconds: seen.append(seconds))
    oracle = make_oracle(translated("p02.pddl"), jobs=1)
    try:
        assert oracle.solve(time_limit=30).status == SOLVED
        assert oracle.solve(frozenset([0]), time_limit=30, cpu_limit=3).status == SOLVED
        oracle.solve(frozenset([1]))  # no cap at all: no backstop
    finally:
        oracle.close()
    assert seen[:2] == [30 + fd_search.ORPHAN_MARGIN_S, 3] and len(seen) == 2


def test_with_search_option_adds_to_the_outermost_call_of_the_last_search():
    from adversarial_translate.adversary.oracle.planner_config import with_search_option

    assert with_search_option(("--search", "astar(lmcut())"), "bound=7") == ("--search", "astar(lmcut(), bound=7)")
    assert with_search_option(("--evaluator", "h=ff()", "--search", "lazy_greedy([h], preferred=[h])"),
                              "max_time=0.5")[-1] == "lazy_greedy([h], preferred=[h], max_time=0.5)"
    assert with_search_option(("--search", "eager_greedy()"), "max_time=1") == ("--search", "eager_greedy(max_time=1)")


def test_a_time_capped_search_stops_itself_and_says_it_gave_up():
    """FD's max_time ends blind A* on p06 (no answer in a CPU second) with SEARCH_UNSOLVED_INCOMPLETE: gave-up,
    never unsolvable; an alias (lama-first) is capped as well, our own symbolic search is not."""
    from adversarial_translate.adversary.oracle.fd_search import GAVE_UP
    from adversarial_translate.adversary.oracle.planner_config import PlannerConfig, time_capped
    from conftest import AIR_CARGO, DOMAIN, translate

    capped = time_capped(from_text("astar(blind())"), 0.2)
    assert capped.search_args == ("--search", "astar(blind(), max_time=0.2)") and capped.optimal
    oracle = Oracle(translate(DOMAIN, AIR_CARGO / "p06.pddl"), capped, Budget(None), jobs=1)
    try:
        assert oracle.solve(time_limit=5).status == GAVE_UP
    finally:
        oracle.close()
    assert "max_time=0.2" in time_capped(from_text("lama-first"), 0.2).search_args[-1]
    assert time_capped(PlannerConfig("own", ("--search", "x()"), command=("own-binary",)), 0.2) is None
