"""experiments/online.py: online and offline runs of one grid through every lab step, the parsers on an
online run, and the validator's rule that an operator is gone only from its removal on."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, benchmarks_root
from test_experiments import parse, run_driver

pytest.importorskip("lab")
EXPERIMENTS = REPO / "experiments"
sys.path.insert(0, str(EXPERIMENTS))

import validate_plan  # noqa: E402

TASKS = REPO / "misc" / "tests" / "tasks"
ROADS = (str(TASKS / "roads-domain.pddl"), str(TASKS / "roads.pddl"))
SHARED = benchmarks_root()


def test_parsers_and_validator_on_an_online_run(tmp_path):
    code = run_driver(tmp_path, "--adversary", "k=2,mode=online", *ROADS, "--search", "astar(lmcut())")
    assert code == 0
    props = parse(tmp_path)
    assert props["adv_method"] == "online-informed" and props["cost"] == 9 and props["adv_online_ending"] == "goal"
    assert props["adv_online_interventions"] == 2 and props["adv_online_replans"] == 2
    assert "unexplained_errors" not in props
    record = validate_plan.validate(*map(Path, ROADS), tmp_path)
    assert record["status"] == "valid" and record["uses_removed"] == [] and record["cost"] == 9
    # an operator applied after its removal makes the plan invalid: move the removals to step 0 and claim
    # the first drive was removed too
    report = json.loads((tmp_path / "adversary.json").read_text())
    for intervention in report["online"]["interventions"]:
        intervention["step"] = 0
    report["online"]["interventions"][0]["operators"].append("(drive t1 a b)")
    (tmp_path / "adversary.json").write_text(json.dumps(report))
    again = validate_plan.validate(*map(Path, ROADS), tmp_path)
    assert again["status"] == "invalid" and again["uses_removed"] == ["(drive t1 a b)"]


@pytest.mark.skipif(SHARED is None or not (SHARED / "hiking-opt14-strips").is_dir(), reason="no shared benchmarks")
def test_online_experiment_end_to_end(tmp_path):
    env = dict(os.environ, ADV_EXP_DATA_DIR=str(tmp_path))
    done = subprocess.run([sys.executable, str(EXPERIMENTS / "online.py"), "--suite",
                           "hiking-opt14-strips:ptesting-1-2-3.pddl", "--budgets", "0,1", "--online-threats",
                           "informed,blackbox", "--methods", "window", "--threats", "none;keep=solvable",
                           "--time-limit", "60", "--memory-limit", "2048", "--processes", "1", "--all"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr[-3000:]
    props = json.loads((tmp_path / "online-eval" / "properties").read_text())
    runs = {r["algorithm"]: r for r in props.values()}
    assert set(runs) == {"ffcea-k0", "ffcea-window-k1", "ffcea-window-k1-keep=solvable",
                         "ffcea-online-informed-k1", "ffcea-online-blackbox-k1",
                         "ffcea-online-informed-k1-keep=solvable", "ffcea-online-blackbox-k1-keep=solvable"}
    assert not any("unexplained_errors" in r for r in runs.values())
    kept = runs["ffcea-online-informed-k1-keep=solvable"]
    assert kept["adv_method"] == "online-informed" and kept["adv_online_ending"] == "goal"
    assert kept["cost"] > runs["ffcea-k0"]["cost"] and kept["adv_success"] == 1
    assert runs["ffcea-online-informed-k1"]["adv_outcome"] == "unsolvable"
    table = (tmp_path / "online-eval" / "adversary-tables.md").read_text()
    assert "online-informed [keep=solvable]" in table and "online-blackbox" in table
    assert (tmp_path / "online-eval" / "success-vs-budget.png").stat().st_size > 0


def test_an_unknown_online_threat_is_one_line_and_36(tmp_path):
    env = dict(os.environ, ADV_EXP_DATA_DIR=str(tmp_path))
    done = subprocess.run([sys.executable, str(EXPERIMENTS / "online.py"), "--online-threats", "psychic", "--all"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert done.returncode == 36 and "psychic" in done.stderr and len(done.stderr.strip().splitlines()) == 1
