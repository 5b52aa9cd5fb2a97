"""Two runs in one directory: the second is refused at once (one line, FD's driver input error),
touching nothing, and the first runs to its end with its own output.sas."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from adversarial_driver.run_lock import RunLock, RunLocked
from adversarial_translate.errors import code
from conftest import AIR_CARGO, DOMAIN, REPO, check_report_file
from fault_drill import MAIN_THREAD_SPEC, search_running

import pytest

SEARCH = ["--search", "astar(lmcut())"]


def driver(run_dir: Path, spec: str, problem: str = "p06.pddl", **popen) -> subprocess.Popen:
    cmd = [sys.executable, str(REPO / "fast-downward.py"), "--adversary", spec, str(DOMAIN),
           str(AIR_CARGO / problem), *SEARCH]
    return subprocess.Popen(cmd, cwd=run_dir, text=True, **popen)


def snapshot(directory: Path) -> dict[str, tuple[int, int, bytes]]:
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns, p.read_bytes()) for p in directory.iterdir()}


def test_a_second_run_in_the_same_directory_is_refused_at_once(tmp_path):
    first = driver(tmp_path, MAIN_THREAD_SPEC, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while not search_running(tmp_path, tmp_path):
            assert time.monotonic() < deadline and first.poll() is None, "the first attack never started"
            time.sleep(0.05)
        before = snapshot(tmp_path)
        assert ".output.sas.lock" in before
        second = driver(tmp_path, "k=1,method=list,ops=(fly p1 jfk sfo)", "p02.pddl",
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        out, err = second.communicate(timeout=120)
        assert first.poll() is None, "the first run ended before the second was refused: no overlap tested"
        assert second.returncode == code("DRIVER_INPUT_ERROR")
        assert err.strip().splitlines() == [
            "adversary: another run is using output.sas (it holds .output.sas.lock); run it in another directory"]
        assert out == ""
        assert snapshot(tmp_path) == before
        first_out, first_err = first.communicate(timeout=300)
    finally:
        if first.poll() is None:
            first.kill()
            first.communicate()
    assert first.returncode == 0, first_err
    report = check_report_file(tmp_path / "adversary.json")
    plan = [line for line in (tmp_path / "sas_plan").read_text().splitlines() if line.startswith("(")]
    assert report["removed"] and not set(report["removed"]) & set(plan)
    assert not (tmp_path / ".output.sas.lock").exists()


def test_a_lock_file_left_by_a_killed_run_blocks_nobody(tmp_path):
    (tmp_path / ".output.sas.lock").write_text("")  # the kernel released the flock when that run died
    run = driver(tmp_path, "k=1,method=list,ops=(fly p1 jfk sfo)", "p02.pddl",
                 stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    out, err = run.communicate(timeout=300)
    assert run.returncode == 0, err
    assert sorted(os.listdir(tmp_path)) == ["adversary.json", "sas_plan"]


def test_the_lock_is_exclusive_and_its_removal_does_not_let_two_in(tmp_path):
    holder, other = RunLock(tmp_path / "output.sas"), RunLock(tmp_path / "output.sas")
    holder.acquire()
    with pytest.raises(RunLocked):
        other.acquire()
    holder.release()
    assert not holder.path.exists()
    other.acquire()  # a fresh lock file after the holder removed its own
    third = RunLock(tmp_path / "output.sas")
    with pytest.raises(RunLocked):
        third.acquire()
    other.release()
