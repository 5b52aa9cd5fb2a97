"""The attacked task as PDDL (export/attacked_pddl.py): the round trip through FD and Unified Planning.

For each attack, FD's optimal search on the exported domain and problem must find the same optimum
(or the same unsolvability) as the agent's optimal search on the attacked SAS task in the same run,
in both blocking modes; unified-planning must parse the files.
"""

from __future__ import annotations

import pytest

from adversarial_translate.export.attacked_pddl import AttackedTask, ExportError, attacked_pddl
from adversarial_translate.benchmarks import benchmarks_root
from adversarial_translate.errors import code
from conftest import AIR_CARGO, DOMAIN, REPO

TASKS = REPO / "misc" / "tests" / "tasks"
OPTIMAL = "astar(lmcut())"
UNSOLVABLE = (code("SEARCH_UNSOLVABLE"), code("TRANSLATE_UNSOLVABLE"))
STACKELBERG = benchmarks_root() / "stackelberg-aaai18" / "aaai18-no-mystery-robustness-rs42-tc1"

CASES = {
    "operators": ("k=1,method=exact", DOMAIN, TASKS / "air-cargo-detours.pddl"),
    "surface": ("k=2,method=bruteforce,surface=(fly * * *)", DOMAIN, AIR_CARGO / "p04.pddl"),
    "facts": ("k=1,method=exact,unit=fact,surface=(connected * *)", TASKS / "roads-domain.pddl", TASKS / "roads.pddl"),
    "unsolvable": ("k=2,method=landmark", DOMAIN, AIR_CARGO / "p02.pddl"),
}


def _outcome(run) -> int | str:
    if run.returncode in UNSOLVABLE:
        return "unsolvable"
    assert run.returncode == 0, run.stderr
    return run.cost()


def _round_trip(fast_downward, spec: str, domain, problem, mode: str) -> tuple[int | str, dict, str]:
    attacked = fast_downward("--adversary", f"{spec},pddl={mode}", "--adversary-pddl", "out", domain, problem,
                             "--search", OPTIMAL)
    expected = _outcome(attacked)
    report = attacked.report()
    out = attacked.cwd / "out"
    exported = fast_downward(out / "domain.pddl", out / "problem.pddl", "--search", OPTIMAL, fd=True)
    assert _outcome(exported) == expected
    return expected, report, (out / "domain.pddl").read_text()


@pytest.mark.parametrize("mode", ["negative", "positive"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_exported_task_has_the_attacked_optimum(fast_downward, case, mode):
    spec, domain, problem = CASES[case]
    outcome, report, text = _round_trip(fast_downward, spec, domain, problem, mode)
    assert report["removed"], "the attack removed nothing: the round trip would show nothing"
    assert ("(not (blocked-" in text) == (mode == "negative")
    assert ("(allowed-" in text) == (mode == "positive")
    if case == "unsolvable":
        assert outcome == "unsolvable"


@pytest.mark.skipif(not STACKELBERG.is_dir(), reason="shared Stackelberg benchmarks not found")
def test_stackelberg_task_exports_the_followers_task(fast_downward):
    outcome, report, text = _round_trip(fast_downward, "k=1,method=exact", STACKELBERG / "domain.pddl",
                                        STACKELBERG / "prob25.pddl", "negative")
    assert report["unit"] == "stackelberg" and report["removed"]
    assert "fix_" not in text.replace("fix_vehicle", "")


def test_unified_planning_parses_both_modes(fast_downward):
    from unified_planning.io import PDDLReader

    spec, domain, problem = CASES["facts"]
    for mode in ("negative", "positive"):
        run = fast_downward("--adversary", f"{spec},pddl={mode}", "--adversary-pddl", mode, "--translate",
                            domain, problem)
        assert run.returncode == 0, run.stderr
        parsed = PDDLReader().parse_problem(str(run.cwd / mode / "domain.pddl"), str(run.cwd / mode / "problem.pddl"))
        removed = run.report()["units"][0]["facts"][0]
        assert removed not in {str(f).lower() for f, v in parsed.explicit_initial_values.items() if v.is_true()}


def _task(removed, kept=(), facts=()):
    return AttackedTask(list(removed), list(kept), list(facts))


def test_guard_all_gives_every_schema_a_predicate_and_keeps_the_rest_of_the_domain():
    domain, problem = attacked_pddl(DOMAIN.read_text(), (AIR_CARGO / "p02.pddl").read_text(), _task([]), guard="all")
    for schema in ("load", "unload", "fly"):
        assert f"(blocked-{schema} " in domain
    assert "(blocked-" not in problem
    assert domain.count("(:action ") == 3


def test_a_fresh_name_never_clashes_with_the_domains():
    text = DOMAIN.read_text().replace("(in ?c - cargo ?p - plane)", "(in ?c - cargo ?p - plane) (blocked-fly ?x)")
    domain, problem = attacked_pddl(text, (AIR_CARGO / "p02.pddl").read_text(), _task(["(fly p1 sfo jfk)"]))
    assert "(not (blocked-fly-1 ?p ?from ?to))" in domain and "(blocked-fly-1 p1 sfo jfk)" in problem


@pytest.mark.parametrize("task, message", [
    (_task(["(teleport p1)"]), "no action of the domain"),
    (_task(["(fly p1 sfo)"]), "does not match"),
    (_task(["(fly p1 sfo jfk)"], kept=["(fly p1 sfo jfk)"]), "disjunctive precondition"),
    (_task([], facts=["(at p1 nowhere)"]), "not in the problem's :init"),
])
def test_attacks_pddl_cannot_express_are_refused(task, message):
    with pytest.raises(ExportError, match=message):
        attacked_pddl(DOMAIN.read_text(), (AIR_CARGO / "p02.pddl").read_text(), task)


def test_bad_export_leaves_no_files_and_exits_with_fds_code(fast_downward):
    run = fast_downward("--adversary", "k=1,pddl=sideways", "--adversary-pddl", "out", "--translate", DOMAIN,
                        AIR_CARGO / "p02.pddl")
    assert run.returncode == code("DRIVER_INPUT_ERROR") and run.stderr.count("\n") == 1, run.stderr
    assert not (run.cwd / "out").exists() and not (run.cwd / "output.sas").exists()
