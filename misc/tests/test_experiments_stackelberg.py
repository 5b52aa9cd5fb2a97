"""experiments/stackelberg.py: the frontier over Stackelberg tasks through every lab step to the coverage report
(the real curve on shared nomystery tasks), its parsers on what the curve leaves behind, and its options."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from conftest import REPO, benchmarks_root

pytest.importorskip("lab")
EXPERIMENTS = REPO / "experiments"
sys.path.insert(0, str(EXPERIMENTS))

import parsers  # noqa: E402
from lab import tools  # noqa: E402

SHARED = benchmarks_root()
needs_suite = pytest.mark.skipif(SHARED is None or not (SHARED / "stackelberg-aaai18").is_dir(),
                                 reason="no shared Stackelberg benchmarks")


def run_experiment(tmp_path, *args: str, timeout: float = 170) -> subprocess.CompletedProcess:
    env = dict(os.environ, ADV_EXP_DATA_DIR=str(tmp_path))
    return subprocess.run([sys.executable, str(EXPERIMENTS / "stackelberg.py"), *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


@needs_suite
def test_stackelberg_experiment_end_to_end(tmp_path):
    """Two tasks whose frontier is done in well under a second, one (prob06: no base optimum within 20 s)
    left incomplete at the limit, each under two threat models; every step, then the parsed values."""
    done = run_experiment(tmp_path, "--suite", "nomystery-tc1:prob25,nomystery-tc2:prob25,nomystery-tc1:prob06",
                          "--threats", "none;keep=solvable", "--time-limit", "3", "--memory-limit", "2048",
                          "--processes", "1", "--all")
    assert done.returncode == 0, done.stderr[-3000:]
    eval_dir = tmp_path / "stackelberg-eval"
    props = json.loads((eval_dir / "properties").read_text())
    runs = {(r["domain"], r["problem"], r["adv_threat"]): r for r in props.values()}
    assert len(runs) == 6 and not any("unexplained_errors" in r for r in runs.values())
    tc1, tc2 = runs[("nomystery-tc1", "prob25.pddl", "none")], runs[("nomystery-tc2", "prob25.pddl", "none")]
    assert tc1["frontier"] == [[0, 4], [1, 5]] and tc1["frontier_size"] == 2
    assert tc2["frontier"] == [[0, 4], [1, 5], [2, None]] and tc2["frontier_size"] == 3
    kept = runs[("nomystery-tc2", "prob25.pddl", "keep=solvable")]
    assert kept["frontier"] == [[0, 4], [1, 5]] and kept["algorithm"] == "frontier-keep=solvable"
    for run in (tc1, tc2, kept):
        assert run["coverage"] == 1 and run["frontier_status"] == "complete" and run["adv_unit"] == "stackelberg"
        assert 0 < run["frontier_time"] <= 3 and run["base_cost"] == 4 and run["curve_exit_code"] == 0
    for threat in ("none", "keep=solvable"):
        hard = runs[("nomystery-tc1", "prob06.pddl", threat)]
        assert hard["coverage"] == 0 and hard["frontier_status"] == "incomplete" and hard["frontier_complete"] == 0
        assert hard["frontier_open_because"] == "timeout" and hard["frontier_time"] >= 3
    summary = json.loads((eval_dir / "coverage.json").read_text())
    assert summary["covered"] == 4 and len(summary["tasks"]) == 6
    families = {(c["family"], c["threat"]): c for c in summary["families"]}
    assert families[("nomystery-tc1", "none")]["covered"] == 1 and families[("nomystery-tc1", "none")]["tasks"] == 2
    assert families[("nomystery-tc2", "keep=solvable")]["coverage"] == 100.0
    text = (eval_dir / "coverage.md").read_text()
    assert "| nomystery-tc1 | none | 2 | 1 | 50.0 |" in text
    assert "| nomystery-tc2 | prob25.pddl | none | complete |" in text
    assert "| 3 | (0, 4) (1, 5) (2, unsolvable) |" in text
    assert "| nomystery-tc1 | prob06.pddl | keep=solvable | incomplete (timeout) |" in text
    assert (eval_dir / "absolute.html").stat().st_size > 0


def test_parsers_on_a_run_that_lab_stopped(tmp_path):
    """No frontier.json, lab's limit in driver.log: a timeout, not covered, timed by lab's clock."""
    (tmp_path / "driver.log").write_text("2026-01-01 00:00:00,000 INFO     curve exceeded wall-clock time limit: "
                                         "33.10s > 33s\n2026-01-01 00:00:34,000 INFO     curve wall-clock time: "
                                         "34.02s\n2026-01-01 00:00:34,000 INFO     curve exit code: -15\n")
    props = tools.Properties(filename=tmp_path / "properties")
    props["time_limit"] = 3
    for parser in parsers.frontier_parsers():
        parser.parse(tmp_path, props)
    assert props["frontier_status"] == "timeout" and props["coverage"] == 0 and props["curve_exit_code"] == -15
    assert props["frontier_time"] == 34.02 and "frontier" not in props


@pytest.mark.parametrize("args,message", [pytest.param(["--suite", "nosuch-family"], "no benchmark family",
                                                       marks=needs_suite),
                                          (["--threats", "keep=never"], "bad value for keep"),
                                          (["--time-limit", "0"], ">= 1")])
def test_stackelberg_options_are_checked_in_one_line(tmp_path, args, message):
    done = run_experiment(tmp_path, *args, "--all", timeout=60)
    assert done.returncode == 36 and message in done.stderr, done.stderr[-2000:]
    assert "Traceback" not in done.stderr + done.stdout and len(done.stderr.strip().splitlines()) == 1


def test_runs_carry_the_limits_and_threat_options_and_slurm_is_an_environment(tmp_path, monkeypatch):
    from downward.suites import Task

    import slurm_env
    import grid_settings
    from stackelberg import FrontierExperiment, SLACK_S

    monkeypatch.setenv("ADV_EXP_ENVIRONMENT", "slurm")
    monkeypatch.setenv("ADV_EXP_THREATS", "none;surface=(fly * * jfk),keep=solvable")
    settings = grid_settings.Settings.from_env(time_limit=7, memory_limit=1024)
    exp = FrontierExperiment(settings, path=str(tmp_path / "exp"))
    assert isinstance(exp.environment, slurm_env.EnvSlurmEnvironment)
    cargo = REPO / "examples" / "air-cargo"
    exp.add_task_runs([Task("air-cargo", "p02.pddl", problem_file=cargo / "p02.pddl",
                            domain_file=cargo / "domain.pddl")])
    runs = {run.properties["algorithm"]: run for run in exp.runs}
    assert set(runs) == {"frontier", "frontier-surface=(fly * * jfk),keep=solvable"}
    command, limits = runs["frontier-surface=(fly * * jfk),keep=solvable"].commands["curve"]
    assert command[-8:] == ["--time-limit", "7", "--surface", "(fly * * jfk)", "--keep", "solvable", "--out", "."]
    assert limits["time_limit"] == limits["wall_time_limit"] == 7 + SLACK_S and limits["memory_limit"] == 1024
    assert "--surface" not in runs["frontier"].commands["curve"][0]
