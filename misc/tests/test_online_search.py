"""mode=online through ./fast-downward.py: the executed plan file, FD's log lines and exit codes."""

from conftest import AIR_CARGO, DOMAIN, REPO

from adversarial_translate.errors import code

TASKS = REPO / "misc" / "tests" / "tasks"
ROADS = (TASKS / "roads-domain.pddl", TASKS / "roads.pddl")
SEARCH = ["--search", "astar(lmcut())"]


def test_the_executed_plan_is_the_plan_file_and_its_cost_what_lab_reads(fast_downward):
    run = fast_downward("--adversary", "k=2,mode=online", *ROADS, *SEARCH)
    assert run.returncode == 0, run.stderr
    report = run.report()
    assert report["mode"] == "online" and report["method"] == "online"
    assert report["online"]["executed_cost"] == run.cost() == 9 and report["online"]["base_cost"] == 3
    assert run.plan() == report["online"]["trajectory"]
    assert "\nPlan cost: 9\n" in run.stdout and f"Plan length: {len(run.plan())} step(s)." in run.stdout
    assert report["budget_used"] == 2 and len(report["removed"]) == 2
    offline = fast_downward("--adversary", "k=2,method=exact", *ROADS, *SEARCH)
    assert offline.returncode == 0 and offline.cost() == 5  # the offline optimum: online hurts more


def test_an_agent_left_without_a_plan_ends_unsolvable_and_stale_plans_go(fast_downward, tmp_path):
    """output.sas is the world at the end (the agent's state, the roads closed): FD proves it unsolvable,
    though the task minus the same roads from the start is not (a-b-c ... the truck stood at d)."""
    (tmp_path / "sas_plan").write_text("(stale)\n")
    (tmp_path / "sas_plan.2").write_text("(stale)\n")
    run = fast_downward("--keep-sas-file", "--adversary", "k=3,mode=online", *ROADS, *SEARCH)
    assert run.returncode == code("SEARCH_UNSOLVABLE"), run.stderr
    assert not (tmp_path / "sas_plan").exists() and not (tmp_path / "sas_plan.2").exists()
    again = fast_downward("output.sas", *SEARCH, fd=True)
    assert again.returncode == code("SEARCH_UNSOLVABLE")
    online = run.report()["online"]
    assert online["ending"] == "unsolvable" and online["attack_succeeded"] and online["executed_cost"] is None


def test_k0_executes_the_agents_plan(fast_downward):
    run = fast_downward("--adversary", "k=0,mode=online", DOMAIN, AIR_CARGO / "p02.pddl", *SEARCH)
    plain = fast_downward(DOMAIN, AIR_CARGO / "p02.pddl", *SEARCH, fd=True)
    assert run.returncode == plain.returncode == 0
    assert run.cost() == plain.cost() and run.report()["online"]["replans"] == 0


def test_bad_online_requests_are_one_line_and_fds_codes(fast_downward, tmp_path):
    cases = [(["--adversary", "k=1,mode=online,method=window"], code("DRIVER_INPUT_ERROR"), "method="),
             (["--adversary", "k=1,mode=online,threat=psychic"], code("DRIVER_INPUT_ERROR"), "threat"),
             (["--adversary", "k=1,mode=online", "--adversary-pddl", str(tmp_path / "out")],
              code("DRIVER_INPUT_ERROR"), "--adversary-pddl")]
    for args, expected, word in cases:
        run = fast_downward(*args, *ROADS, *SEARCH)
        assert run.returncode == expected, (args, run.stderr)
        assert word in run.stderr and len(run.stderr.strip().splitlines()) == 1 and "Traceback" not in run.stderr
    portfolio = fast_downward("--adversary", "k=1,mode=online", "--alias", "seq-opt-fdss-1", *ROADS)
    assert portfolio.returncode == code("DRIVER_INPUT_ERROR") and "search options" in portfolio.stderr
    axioms = TASKS / "derived-domain.pddl"
    problem = tmp_path / "derived.pddl"
    problem.write_text("(define (problem p) (:domain derived) (:init) (:goal (done)))")
    run = fast_downward("--adversary", "k=1,mode=online", axioms, problem, *SEARCH)
    assert run.returncode == code("SEARCH_UNSUPPORTED") and "axioms" in run.stderr


def test_a_refused_online_run_leaves_the_old_plan(fast_downward, tmp_path):
    (tmp_path / "sas_plan").write_text("(old)\n")
    run = fast_downward("--translate", "--adversary", "k=1,mode=online", *ROADS)
    assert run.returncode == code("DRIVER_INPUT_ERROR") and "search options" in run.stderr
    assert (tmp_path / "sas_plan").read_text() == "(old)\n"
