"""End to end through ./fast-downward.py with the real FD binary."""

import json
import re

import pytest

from conftest import AIR_CARGO, DOMAIN

SEARCH = ["--search", "astar(lmcut())"]


def attack(fast_downward, spec, problem="p02.pddl", *extra):
    return fast_downward(*extra, "--adversary", spec, DOMAIN, AIR_CARGO / problem, *SEARCH)


def test_without_adversary_the_result_is_fds_own(fast_downward):
    ours = fast_downward(DOMAIN, AIR_CARGO / "p04.pddl", *SEARCH)
    ours_plan, ours_cost = ours.plan(), ours.cost()
    theirs = fast_downward(DOMAIN, AIR_CARGO / "p04.pddl", *SEARCH, fd=True)
    assert ours.returncode == theirs.returncode == 0
    assert ours_plan == theirs.plan() and ours_cost == theirs.cost() == 12
    assert not (ours.cwd / "adversary.json").exists()
    assert "Adversary" not in ours.stdout


def test_list_changes_the_optimal_cost_as_computed_by_hand(fast_downward):
    # Without (load c1 p1 sfo) and (load c2 p2 jfk) the planes must swap airports first:
    # fly p2, load c1 p2, fly p1, load c2 p1, fly p2, unload c1, fly p1, unload c2 = 8 (was 6).
    run = attack(fast_downward, "k=2,method=list,ops=(load c1 p1 sfo)(LOAD  c2 p2 jfk)")
    assert run.returncode == 0, run.stderr
    assert run.cost() == 8
    report = run.report()
    assert report["removed"] == ["(load c1 p1 sfo)", "(load c2 p2 jfk)"]
    assert (report["operators_before"], report["operators_after"]) == (20, 18)
    assert "Adversary removed operator 1: (load c1 p1 sfo)" in run.stdout


def test_list_from_a_file_and_unknown_names(fast_downward, tmp_path):
    # A sas_plan-style file: p2 can still carry both cargos, 6 steps; both planes grounded: none.
    (tmp_path / "one.txt").write_text("(fly p1 sfo jfk)\n; cost = 1 (unit cost)\n")
    run = attack(fast_downward, "k=2,method=list,ops-file=one.txt")
    assert run.returncode == 0 and run.cost() == 6
    (tmp_path / "two.txt").write_text("(fly p1 sfo jfk)\n(fly p2 jfk sfo)\n")
    assert attack(fast_downward, "k=2,method=list,ops-file=two.txt").returncode == 11
    bad = attack(fast_downward, "k=1,method=list,ops=(fly p1 sfo lax)")
    assert bad.returncode == 36
    assert "unknown operator (fly p1 sfo lax)" in bad.stderr
    assert "Traceback" not in bad.stderr + bad.stdout


def test_bruteforce_k1_increases_the_optimal_cost(fast_downward):
    run = attack(fast_downward, "k=1,method=bruteforce", "p06.pddl")
    assert run.returncode == 0, run.stderr
    report = run.report()
    assert report["base_cost"] == 17 and run.cost() == 18
    assert report["removals"][0]["predicted_cost"] == 18
    assert report["removed"][0] not in run.plan()


def test_bruteforce_makes_the_one_plane_task_unsolvable(fast_downward):
    run = attack(fast_downward, "k=2,method=bruteforce,jobs=1", "p03-one-plane.pddl")
    assert run.returncode == 11
    report = run.report()
    assert report["attacked_unsolvable"] is True and len(report["removed"]) == 1


@pytest.mark.parametrize("method", ["random", "random-plan", "bruteforce"])
def test_agent_never_uses_a_removed_operator_and_seeds_repeat(fast_downward, method):
    runs = [attack(fast_downward, f"k=3,method={method},seed=7", "p04.pddl",
                   "--plan-file", f"plan{i}", "--adversary-report", f"report{i}.json") for i in (1, 2)]
    reports = [run.report(f"report{i}.json") for i, run in zip((1, 2), runs)]
    assert reports[0]["removed"] == reports[1]["removed"]
    assert len(reports[0]["removed"]) == 3
    for i, run in zip((1, 2), runs):
        if run.returncode == 0:
            assert not set(run.plan(f"plan{i}")) & set(reports[0]["removed"])
        else:
            assert run.returncode == 11


def test_other_seed_other_random_removals(fast_downward):
    first = attack(fast_downward, "k=3,method=random,seed=1", "p04.pddl", "--adversary-report", "a.json")
    second = attack(fast_downward, "k=3,method=random,seed=2", "p04.pddl", "--adversary-report", "b.json")
    assert first.report("a.json")["removed"] != second.report("b.json")["removed"]


def test_report_contract(fast_downward):
    run = attack(fast_downward, "k=1,method=random-plan,seed=3", "p02.pddl")
    report = run.report()
    for key in ("method", "k", "seed", "removed", "operators_before", "operators_after",
                "adversary_time_s", "attacked_unsolvable", "fd_version", "version", "removals"):
        assert key in report
    assert report["fd_version"] == "26.6" and report["method"] == "random-plan"
    assert [p.name for p in run.cwd.iterdir() if p.name.endswith(".tmp")] == []


def test_k_larger_than_the_task_removes_what_exists(fast_downward):
    run = attack(fast_downward, "k=50,method=random", "p02.pddl")
    assert run.returncode == 11
    report = run.report()
    assert report["operators_after"] == 0 and len(report["removed"]) == 20
    assert any("exceeds the 20 grounded operators" in note for note in report["notes"])


def test_translate_only_writes_the_attacked_task_for_many_searches(fast_downward):
    run = fast_downward("--translate", "--adversary", "k=2,method=list,ops=(load c1 p1 sfo)(load c2 p2 jfk)",
                        DOMAIN, AIR_CARGO / "p02.pddl")
    assert run.returncode == 0
    sas = (run.cwd / "output.sas").read_text()
    assert "\nload c1 p1 sfo\n" not in sas and "\nload c1 p2 sfo\n" in sas
    for config in ("astar(lmcut())", "astar(blind())"):
        search = fast_downward("output.sas", "--search", config)
        assert search.returncode == 0 and search.cost() == 8


def test_adversary_report_path_follows_the_plan_file(fast_downward):
    run = attack(fast_downward, "k=1,method=random", "p02.pddl", "--plan-file", "sub/plan")
    # The report goes beside the plan file, whose directory must exist (FD's rule too).
    assert run.returncode == 36 and "does not exist" in run.stderr
    (run.cwd / "sub").mkdir(exist_ok=True)
    run = attack(fast_downward, "k=1,method=random", "p02.pddl", "--plan-file", "sub/plan")
    assert run.returncode in (0, 11)
    assert json.loads((run.cwd / "sub" / "adversary.json").read_text())["method"] == "random"


@pytest.mark.parametrize("spec, message", [
    ("k=-1", "must be >= 0"),
    ("k=x", "expected an integer"),
    ("method=random", "k=INT is required"),
    ("k=1,method=magic", "unknown method 'magic'"),
    ("k=1,method=random,color=red", "valid keys"),
])
def test_bad_spec_is_a_driver_input_error(fast_downward, spec, message):
    run = attack(fast_downward, spec)
    assert run.returncode == 36
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and lines[0].startswith("adversary:")


def test_missing_and_unparsable_input_files(fast_downward, tmp_path):
    missing = fast_downward("--adversary", "k=1,method=random", tmp_path / "nope.pddl",
                            AIR_CARGO / "p02.pddl", *SEARCH)
    assert missing.returncode == 31 and "cannot read domain file" in missing.stderr
    (tmp_path / "broken.pddl").write_text("(define (domain broken) (:action")
    broken = fast_downward("--adversary", "k=1,method=random", tmp_path / "broken.pddl",
                           AIR_CARGO / "p02.pddl", *SEARCH)
    assert broken.returncode == 31
    for run in (missing, broken):
        assert "Traceback" not in run.stdout + run.stderr
        assert not (run.cwd / "adversary.json").exists() and not (run.cwd / "output.sas").exists()


def test_adversary_needs_the_translate_component(fast_downward):
    fast_downward("--translate", DOMAIN, AIR_CARGO / "p02.pddl")
    run = fast_downward("--adversary", "k=1", "output.sas", *SEARCH)
    assert run.returncode == 36 and "translate component" in run.stderr


def test_attack_out_of_time_keeps_the_best_so_far(fast_downward):
    # Five greedy steps of re-planning on p06 take well over 1.5 s on any machine.
    run = attack(fast_downward, "k=5,method=bruteforce,time-limit=1.5,jobs=1", "p06.pddl")
    report = run.report()
    assert report["timed_out"] is True
    assert report["adversary_time_s"] < 4
    assert run.returncode in (0, 11)


def test_overall_time_limit_bounds_the_attack(fast_downward):
    run = attack(fast_downward, "k=3,method=bruteforce", "p06.pddl", "--overall-time-limit", "3")
    assert re.search(r"translator time limit: [23]s", run.stdout)
    report = run.report()
    assert report["adversary_time_s"] < 3


def test_version_names_ours_and_fds(fast_downward):
    from adversarial_translate import __version__, fd_install

    run = fast_downward("--version")
    assert run.returncode == 0
    assert run.stdout.strip() == f"adversarial-downward {__version__} (Fast Downward {fd_install.fd_version()})"


def test_outputs_are_0644_like_fds(fast_downward):
    import os

    mask = os.umask(0)
    os.umask(mask)
    run = fast_downward("--translate", "--adversary", "k=1,method=random", DOMAIN, AIR_CARGO / "p02.pddl")
    assert run.returncode == 0
    for name in ("output.sas", "adversary.json"):
        assert (run.cwd / name).stat().st_mode & 0o777 == 0o666 & ~mask, name
