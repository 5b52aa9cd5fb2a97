"""`./make-robustness-suite.py` (commands/make_robustness_suite.py, export/suite_writer.py): the layout lab
reads, manifests whose optima FD confirms on the written PDDL, resuming, and refusals."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from adversarial_translate.errors import code
from conftest import AIR_CARGO, REPO

SCRIPT = REPO / "make-robustness-suite.py"


def _run(*args, cwd):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], cwd=cwd, capture_output=True, text=True,
                          timeout=300)


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    """air-cargo p02, p04 and the detours task as one suite, attacked by exact at k = 1, 2 (two workers)."""
    root = tmp_path_factory.mktemp("suite")
    source = root / "air-cargo"
    source.mkdir()
    for name in ("domain.pddl", "p02.pddl", "p04.pddl"):
        shutil.copy(AIR_CARGO / name, source / name)
    shutil.copy(REPO / "misc" / "tests" / "tasks" / "air-cargo-detours.pddl", source / "p05-detours.pddl")
    run = _run(source, "--k", "1,2", "--spec", "method=exact", "--out", "out", "--jobs", "2", cwd=root)
    assert run.returncode == 0, run.stderr
    return root, source, run


def test_layout_is_downward_benchmarks_and_lab_reads_it(suite):
    from downward import suites

    root, source, _ = suite
    for k in (1, 2):
        folder = root / "out" / f"air-cargo-k{k}"
        assert sorted(p.name for p in folder.glob("*.pddl")) == ["domain.pddl", "p02.pddl", "p04.pddl", "p05-detours.pddl"]
    tasks = suites.build_suite(str(root / "out"), ["air-cargo-k1", "air-cargo-k2"])
    assert len(tasks) == 6 and {t.problem for t in tasks} == {"p02.pddl", "p04.pddl", "p05-detours.pddl"}


def test_manifest_optima_hold_on_the_written_pddl(suite, fast_downward):
    root, _, _ = suite
    checked = 0
    for k in (1, 2):
        folder = root / "out" / f"air-cargo-k{k}"
        manifest = json.loads((folder / "manifest.json").read_text())
        assert manifest["k"] == k and manifest["done"] == 3 and manifest["errors"] == 0
        for problem, entry in manifest["tasks"].items():
            assert entry["method"] == "exact" and entry["budget_used"] <= k
            run = fast_downward(folder / "domain.pddl", folder / problem, "--search", "astar(lmcut())", fd=True)
            if entry["attacked_unsolvable"]:
                assert run.returncode == code("SEARCH_UNSOLVABLE") or run.returncode == code("TRANSLATE_UNSOLVABLE")
                assert entry["certified_unsolvable"] and entry["attacked_optimum"] is None
            else:
                assert run.returncode == 0, run.stderr
                assert entry["attacked_optimum"] == run.cost()
            checked += 1
    assert checked == 6
    detours = json.loads((root / "out" / "air-cargo-k1" / "manifest.json").read_text())["tasks"]["p05-detours.pddl"]
    assert detours["removed"] and detours["attacked_optimum"] > detours["base_cost"]


def test_a_rerun_resumes_and_other_keys_are_refused(suite):
    root, source, _ = suite
    again = _run(source, "--k", "1,2", "--spec", "method=exact", "--out", "out", cwd=root)
    assert again.returncode == 0 and "0 attacks run, 3 tasks already done" in again.stdout
    other = _run(source, "--k", "1", "--spec", "method=bruteforce", "--out", "out", cwd=root)
    assert other.returncode == code("DRIVER_INPUT_ERROR") and "use another --out" in other.stderr


@pytest.mark.parametrize("args, message", [
    (["--k", "1", "--spec", "k=2"], "give the budgets with --k"),
    (["--k", "x"], "expected an integer"),
    (["--spec", "method=nosuch"], "unknown method"),
])
def test_bad_options_are_one_line_and_fds_input_error(suite, args, message):
    root, source, _ = suite
    run = _run(source, *args, "--out", "bad", cwd=root)
    assert run.returncode == code("DRIVER_INPUT_ERROR") and message in run.stderr and run.stderr.count("\n") == 1
    assert not (root / "bad").exists() or not any((root / "bad").iterdir())


def test_a_failing_task_is_an_error_entry_not_a_crash(tmp_path):
    source = tmp_path / "broken"
    source.mkdir()
    shutil.copy(AIR_CARGO / "domain.pddl", source / "domain.pddl")
    (source / "p01.pddl").write_text("(define (problem p) (:domain air-cargo) (:objects x - nosuchtype)")
    run = _run(source, "--k", "1", "--out", "out", cwd=tmp_path)
    assert run.returncode == code("DRIVER_CRITICAL_ERROR"), run.stderr
    entry = json.loads((tmp_path / "out" / "broken-k1" / "manifest.json").read_text())["tasks"]["p01.pddl"]
    assert entry["status"] == "error" and entry["error"]
    assert not (tmp_path / "out" / "broken-k1" / "p01.pddl").exists()


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_memory_limit_above_a_stricter_outside_limit_keeps_the_outside_one(tmp_path, jobs):
    """Under `ulimit -v` (or Slurm) below --memory-limit the run goes on under the stricter limit; no
    process may raise its own hard limit, and asking to is no reason for a traceback."""
    import resource

    def outside() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (3 * 1024 ** 3, 3 * 1024 ** 3))
    done = subprocess.run([sys.executable, str(REPO / "make-robustness-suite.py"), str(AIR_CARGO), "--k", "1",
                           "--out", str(tmp_path / "out"), "--memory-limit", "4096", "--only", "p02.pddl",
                           "--jobs", jobs], capture_output=True, text=True, timeout=120, preexec_fn=outside)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr[-500:]
    assert (tmp_path / "out" / "air-cargo-k1" / "p02.pddl").is_file()
