"""experiments/planner_robustness.py: three FD configurations and pyperplan on two shared tasks and their attacked
copies (made here by make-robustness-suite) through every lab step, the ranking checked against the runs'
properties; the planner entries, the external planners' parser and the ranking's rules on made-up runs."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from statistics import mean

import pytest

from conftest import REPO, benchmarks_root

pytest.importorskip("lab")
EXPERIMENTS = REPO / "experiments"
sys.path.insert(0, str(EXPERIMENTS))

import aggregate  # noqa: E402
import parsers  # noqa: E402
import planners  # noqa: E402
from lab import tools  # noqa: E402

SHARED = benchmarks_root()
needs_benchmarks = pytest.mark.skipif(SHARED is None or not (SHARED / "gripper").is_dir()
                                      or not (SHARED / "blocks").is_dir(), reason="no shared gripper and blocks")
PLANNERS = "lama-first;lazy-greedy-ff;astar(lmcut());pyperplan"
NAMES = ["lama-first", "lazy-greedy-ff", "astar-lmcut", "pyperplan"]


def make_suite(out, suite: str, problem: str, spec: str) -> None:
    done = subprocess.run([sys.executable, str(REPO / "make-robustness-suite.py"), suite, "--only", problem,
                           "--k", "1", "--spec", spec, "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]


def run_experiment(tmp_path, *args: str, timeout: float = 170) -> subprocess.CompletedProcess:
    env = dict(os.environ, ADV_EXP_DATA_DIR=str(tmp_path / "data"))
    return subprocess.run([sys.executable, str(EXPERIMENTS / "planner_robustness.py"), *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


def expected_rows(runs: list[dict]) -> dict[str, dict]:
    """The ranking's figures for k = 1, recomputed from the properties."""
    rows = {}
    for name in NAMES:
        mine = {(r["domain"], r["problem"], r["adv_k"]): r for r in runs if r["agent"] == name}
        base = {key[:2]: r for key, r in mine.items() if key[2] == 0}
        attacked = {key[:2]: r for key, r in mine.items() if key[2] == 1}
        ok = {key: r.get("adv_outcome") == "solved" and r.get("val_status") == "valid" for key, r in mine.items()}
        both = [t for t in attacked if ok[(*t, 1)] and ok[(*t, 0)]]
        solved = sum(ok[(*t, 1)] for t in attacked)
        base_solved = sum(ok[(*t, 0)] for t in attacked)
        proved = sum(r["adv_outcome"] == "unsolvable" and r["certified_unsolvable"] == 1 for r in attacked.values())
        rows[name] = {"tasks": len(attacked), "base_solved": base_solved, "solved": solved,
                      "proved_certified": proved, "coverage_kept": 100.0 * solved / base_solved,
                      "answers_kept": 100.0 * (solved + proved) / base_solved,
                      "mean_cost_ratio": mean(attacked[t]["cost"] / base[t]["cost"] for t in both),
                      "mean_time_ratio": mean(max(attacked[t]["planner_time"], 0.01) / max(base[t]["planner_time"],
                                                                                           0.01) for t in both)}
    return rows


@needs_benchmarks
def test_planner_robustness_end_to_end(tmp_path):
    """blocks probBLOCKS-4-1 attacked by the exact method under keep=solvable (its optimum 10 -> 14, proved) and
    gripper prob01 made unsolvable with a certificate, both with allowed-* predicates for pyperplan."""
    suites = tmp_path / "suites"
    make_suite(suites, "blocks", "probBLOCKS-4-1", "pddl=positive,keep=solvable,method=exact")
    make_suite(suites, "gripper", "prob01", "pddl=positive")
    manifest = json.loads((suites / "blocks-k1" / "manifest.json").read_text())["tasks"]["probBLOCKS-4-1.pddl"]
    assert (manifest["base_cost"], manifest["attacked_optimum"]) == (10, 14)
    done = run_experiment(tmp_path, "--robustness-suites", "suites", "--planners", PLANNERS, "--time-limit", "30",
                          "--memory-limit", "2048", "--processes", "2", "--all")
    assert done.returncode == 0, done.stderr[-3000:]
    eval_dir = tmp_path / "data" / "planner-robustness-eval"
    runs = list(json.loads((eval_dir / "properties").read_text()).values())
    assert len(runs) == 16 and not any("unexplained_errors" in r for r in runs)
    assert {r["algorithm"] for r in runs} == {f"{n}@k{k}" for n in NAMES for k in (0, 1)}
    by = {(r["agent"], r["domain"], r["adv_k"]): r for r in runs}
    assert by[("astar-lmcut", "blocks", 0)]["cost"] == 10 and by[("astar-lmcut", "blocks", 1)]["cost"] == 14
    for name in NAMES:
        blocks, gripper = by[(name, "blocks", 1)], by[(name, "gripper", 1)]
        assert blocks["adv_outcome"] == "solved" and blocks["val_status"] == "valid" and blocks["cost"] >= 14
        assert gripper["adv_outcome"] == "unsolvable" and gripper["certified_unsolvable"] == 1
        assert blocks["certified_unsolvable"] == 0 and blocks["attacked_optimum"] == 14
    pyperplan = [r for r in runs if r["agent"] == "pyperplan"]
    assert all(r["planner_kind"] == "external" for r in pyperplan)
    assert all(r["val_status"] == "valid" and r["planner_time"] > 0 for r in pyperplan if r["adv_outcome"] == "solved")

    ranking = json.loads((eval_dir / "robustness.json").read_text())
    rows = {row["planner"]: row for row in ranking["rows"]}
    for name, expected in expected_rows(runs).items():
        for key, value in expected.items():
            assert rows[name][key] == pytest.approx(value), (name, key)
    order = sorted(NAMES, key=lambda n: (-rows[n]["answers_kept"], -rows[n]["coverage_kept"],
                                         rows[n]["mean_cost_ratio"], rows[n]["mean_time_ratio"], n))
    assert ranking["ranking"] == {"1": order} and [rows[n]["rank"] for n in order] == [1, 2, 3, 4]
    assert ranking["refuted"] == 0
    text = (eval_dir / "robustness.md").read_text()
    first = rows[order[0]]
    assert (f"| 1 | {order[0]} | 2 | 2 | 1 | 50.0 | 1 | 1 | 0 | 100.0 | {first['mean_cost_ratio']:.3f} (1) |"
            in text)
    for name in ["absolute.html", "comparison.html", *(f"scatter-cost-{n}-k1.png" for n in NAMES)]:
        assert (eval_dir / name).stat().st_size > 0
    assert all(f"{n}@k1" in (eval_dir / "comparison.html").read_text() for n in NAMES)


def test_planner_entries():
    lama, ff, astar = planners.parse_planners(["lama-first", "lazy-greedy-ff", "astar(lmcut())"])
    assert (lama.name, lama.driver_options) == ("lama-first", ("--alias", "lama-first"))
    assert ff.component_options[-1] == "lazy_greedy([hff], preferred=[hff])"
    assert (astar.name, astar.component_options) == ("astar-lmcut", ("--search", "astar(lmcut())"))
    mine = planners.parse_planner("mine=tool -x '{a}' ${HOME} {domain} {problem} > {plan}")
    assert mine.kind == "external" and mine.properties()["planner_kind"] == "external"
    # lab formats each argument with str.format and the resources: only {domain} and {problem} are left to it
    assert mine.shell_command().format(domain="d.pddl", problem="p.pddl") == \
        "tool -x '{a}' ${HOME} d.pddl p.pddl > sas_plan"
    assert planners.parse_planner("gbf=pyperplan").name == "gbf"


@pytest.mark.parametrize("entries,message", [(["astar(nosuch())"], "FD rejects"), (["x=--alias nosuch"], "no alias"),
                                             (["t=run {problem} {plan}"], "lacks {domain}"),
                                             (["run {domain} {problem} {plan}"], "needs a name"),
                                             (["lama-first", "lama-first"], "two planners"), (["hello"], "not a known")])
def test_bad_planner_entries(entries, message):
    with pytest.raises(ValueError, match=message.replace("{", r"\{")):
        planners.parse_planners(entries)


def test_options_are_checked_in_one_line(tmp_path):
    (tmp_path / "broken-k1").mkdir()
    for args, message in [([], "--robustness-suites"), (["--robustness-suites", str(tmp_path)], "no robustness suite"),
                          (["--robustness-suites", str(tmp_path), "--planners", "astar(x())"], "--planners"),
                          (["--robustness-suites", str(tmp_path / "broken-k1"), "--budgets", "x"], "integer")]:
        done = run_experiment(tmp_path, *args, "--all", timeout=60)
        assert done.returncode == 36 and message in done.stderr, done.stderr[-2000:]
        assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr
    (tmp_path / "broken-k1" / "manifest.json").write_text("{")
    done = run_experiment(tmp_path, "--robustness-suites", str(tmp_path), "--all", timeout=60)
    assert done.returncode == 36 and "not a robustness suite's manifest" in done.stderr, done.stderr[-2000:]


def parse_external(run_dir, log: str, driver: str, plan: str | None = None, validation: dict | None = None,
                   pattern: str | None = "No solution") -> tools.Properties:
    (run_dir / "static-properties").write_text(json.dumps({"planner_kind": "external",
                                                           "unsolvable_pattern": pattern}))
    (run_dir / "run.log").write_text(log)
    (run_dir / "driver.log").write_text(driver)
    if plan is not None:
        (run_dir / "sas_plan").write_text(plan)
    if validation is not None:
        (run_dir / "validation.json").write_text(json.dumps(validation))
    props = tools.Properties(filename=run_dir / "properties")
    for parser in parsers.planner_parsers():
        parser.parse(run_dir, props)
    return props


def test_external_runs_are_parsed_by_their_plan_log_and_exit_code(tmp_path):
    ok = tmp_path / "ok"
    ok.mkdir()
    props = parse_external(ok, "External planner time: 0.25s\n", "planner exit code: 0\n", "(a)\n(b)\n",
                           {"status": "invalid", "cost": 2.0, "reason": "precondition"})
    assert (props["adv_outcome"], props["cost"], props["planner_time"], props["invalid_plan"]) == ("solved", 2, .25, 1)
    assert props["planner_exit_code"] == 0 and "unexplained_errors" not in props  # FD's parsers left it alone
    cases = [("No solution could be found\n", "planner exit code: 0\n", "unsolvable", "unsolvable"),
             ("", "planner exceeded CPU time limit: 31.00s > 30s\nplanner exit code: -9\n", "gave-up", "timeout"),
             ("", "planner exit code: 0\n", "gave-up", "no-plan"), ("Traceback\n", "planner exit code: 1\n", "error",
                                                                    "exit-code-1")]
    for index, (log, driver, outcome, error) in enumerate(cases):
        run_dir = tmp_path / str(index)
        run_dir.mkdir()
        props = parse_external(run_dir, log, driver)
        assert (props["adv_outcome"], props["error"], props["coverage"]) == (outcome, error, 0)
        assert ("unexplained_errors" in props) == (outcome == "error")


def run(planner: str, k: int, problem: str, outcome: str, cost: float | None = None, time: float = 1.0,
        **extra: object) -> dict:
    return {"agent": planner, "adv_k": k, "domain": "d", "problem": problem, "adv_outcome": outcome, "cost": cost,
            "planner_time": time, "id": [f"{planner}@k{k}", "d", problem], **extra}


def test_the_ranking_rules_on_made_up_runs():
    """An invalid plan is no solution; an unsolvable claim beside another planner's valid plan is refuted (a's
    p3), and so is a certificate beside a valid plan (a's p2); a task whose original has cost 0 gives ratio 1; times floor at 0.01 s."""
    runs = [run("a", 0, "p1", "solved", 4, 0.001), run("a", 1, "p1", "solved", 6, 0.02),
            run("a", 0, "p2", "solved", 0), run("a", 1, "p2", "solved", 0, certified_unsolvable=1),
            run("a", 0, "p3", "solved", 3), run("a", 1, "p3", "unsolvable"),
            run("b", 0, "p1", "solved", 4), run("b", 1, "p1", "solved", 5, invalid_plan=1),
            run("b", 0, "p2", "solved", 0), run("b", 1, "p2", "unsolvable", certified_unsolvable=1),
            run("b", 0, "p3", "gave-up"), run("b", 1, "p3", "solved", 3)]
    rows = {row.planner: row for row in aggregate.robustness(runs)}
    a, b = rows["a"], rows["b"]
    assert (a.base_solved, a.solved, a.proved_other, a.certificate_refuted, a.unsolvable_refuted) == (3, 2, 1, 1, 1)
    assert a.cost_ratios == [1.5, 1.0] and a.time_ratios == [2.0, 1.0] and a.coverage_kept == pytest.approx(200 / 3)
    assert (b.base_solved, b.solved, b.invalid, b.proved_certified, b.answers_kept) == (2, 1, 1, 1, 100.0)
    assert b.cost_ratios == [] and b.mean_cost_ratio is None
    assert aggregate.ranking(rows.values()) == {1: ["b", "a"]}
