"""experiments/robustness_suite.py: robustness suites through lab (one run per task, then the manifests), and
its refusals."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from conftest import REPO, benchmarks_root

pytest.importorskip("lab")
EXPERIMENTS = REPO / "experiments"
SHARED = benchmarks_root()
needs_benchmarks = pytest.mark.skipif(SHARED is None or not (SHARED / "gripper").is_dir(), reason="no benchmarks")


def run_experiment(tmp_path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, ADV_EXP_DATA_DIR=str(tmp_path / "data"))
    return subprocess.run([sys.executable, str(EXPERIMENTS / "robustness_suite.py"), *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)


@needs_benchmarks
def test_suites_through_lab_match_the_command(tmp_path):
    """Three tasks in two suites, k = 1, 2, run by lab two at a time: every run's figures, then manifests equal
    to what the command itself writes for the same tasks."""
    tasks = "gripper:prob01.pddl,gripper:prob02.pddl,blocks:probBLOCKS-4-0.pddl"
    done = run_experiment(tmp_path, "--suite", tasks, "--budgets", "1,2", "--spec", "method=bruteforce",
                          "--time-limit", "30", "--processes", "2", "--out", str(tmp_path / "suites"), "--all")
    assert done.returncode == 0, done.stderr[-3000:]
    props = json.loads((tmp_path / "data" / "robustness-suite-eval" / "properties").read_text())
    assert len(props) == 3
    for run in props.values():
        assert run["suite_exit_code"] == 0 and run["suite_attacks"] == 2 and run["suite_errors"] == 0
    direct = subprocess.run([sys.executable, str(REPO / "make-robustness-suite.py"), str(SHARED / "gripper"),
                             str(SHARED / "blocks"), "--only", "prob01", "prob02", "probBLOCKS-4-0", "--k", "1,2",
                             "--spec", "method=bruteforce", "--out", str(tmp_path / "direct")],
                            capture_output=True, text=True, timeout=300)
    assert direct.returncode == 0, direct.stderr
    for folder in ("gripper-k1", "gripper-k2", "blocks-k1", "blocks-k2"):
        via_lab = json.loads((tmp_path / "suites" / folder / "manifest.json").read_text())
        alone = json.loads((tmp_path / "direct" / folder / "manifest.json").read_text())
        strip = lambda tasks: {p: {k: v for k, v in e.items() if k != "adversary_time_s"} for p, e in tasks.items()}
        assert strip(via_lab["tasks"]) == strip(alone["tasks"]) and via_lab["done"] == len(alone["tasks"]) > 0
        for problem in alone["tasks"]:
            assert (tmp_path / "suites" / folder / problem).read_text() == (tmp_path / "direct" / folder / problem).read_text()


@pytest.mark.parametrize("args, message", [([], "--out DIR is required"),
                                           (["--out", "x", "--spec", "k=3"], "give the budgets with --k"),
                                           (["--out", "x", "--budgets", "0,1"], "k >= 1")])
def test_bad_settings_are_refused_before_any_run(tmp_path, args, message):
    done = run_experiment(tmp_path, "--suite", "gripper:prob01.pddl", *args, "--all")
    assert done.returncode == 36 and message in done.stderr
    assert not (tmp_path / "data").exists()
