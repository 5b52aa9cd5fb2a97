"""SIGINT and SIGTERM during an attack: real processes, counted through /proc (fault_drill.py).

The driver must end the translator, the oracle's `downward` processes and its thread pool, remove
the oracle's temporary directory, leave the previous output.sas and adversary.json as they were,
print one line and exit with 128 + the signal number. Timing is only bounded generously.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from adversarial_translate.errors import signal_exit_code
from conftest import AIR_CARGO, DOMAIN, REPO
from fault_drill import MAIN_THREAD_SPEC, POOL_SPEC, PREVIOUS, drill, processes_of, search_running

pytestmark = pytest.mark.skipif(not Path("/proc/self/cwd").exists(), reason="counts processes through /proc")


@pytest.mark.parametrize("signum, spec", [(signal.SIGTERM, POOL_SPEC), (signal.SIGINT, MAIN_THREAD_SPEC),
                                          (signal.SIGHUP, POOL_SPEC)],
                         ids=["SIGTERM-thread-pool", "SIGINT-main-thread", "SIGHUP-thread-pool"])
def test_a_signal_to_the_driver_stops_everything_and_writes_nothing(tmp_path, signum, spec):
    result = drill(REPO, tmp_path, signum, spec)
    assert result.returncode == signal_exit_code(signum), result.stderr
    assert result.counts() == {"orphans": 0, "temp_dirs_at_exit": 0, "temp_dirs": 0, "clobbered": 0,
                               "new_files": 0, "tracebacks": 0}, result
    assert result.stderr.strip().splitlines() == [f"adversary: stopped by {signal.Signals(signum).name}"]
    assert f"Translator stopped by {signal.Signals(signum).name}" in result.stdout


def test_a_signal_to_the_translator_alone_ends_its_planner_calls(tmp_path):
    """Without the driver's safety net (its process group and private TMPDIR): the translator's own handler."""
    run_dir, tmpdir = tmp_path / "run", tmp_path / "tmp"
    run_dir.mkdir()
    tmpdir.mkdir()
    for name, data in PREVIOUS.items():
        (run_dir / name).write_bytes(data)
    cmd = [sys.executable, "-m", "adversarial_translate", "--adversary", POOL_SPEC, "--adversary-report",
           "adversary.json", "--", str(DOMAIN), str(AIR_CARGO / "p06.pddl"), "--sas-file", "output.sas"]
    translator = subprocess.Popen(cmd, cwd=run_dir, env=dict(os.environ, TMPDIR=str(tmpdir)),
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while not search_running(run_dir, tmpdir):
            assert time.monotonic() < deadline and translator.poll() is None, "the attack never started"
            time.sleep(0.05)
        assert list(tmpdir.glob("adversary-oracle-*"))
        translator.send_signal(signal.SIGTERM)
        stdout, stderr = translator.communicate(timeout=60)
    finally:
        if translator.poll() is None:
            translator.kill()
            translator.communicate()
    assert translator.returncode == signal_exit_code(signal.SIGTERM), stderr
    assert "Translator stopped by SIGTERM" in stdout and "Traceback" not in stdout + stderr
    assert processes_of(run_dir, tmpdir) == {}  # reaped before it exited: nothing to wait for
    assert list(tmpdir.iterdir()) == []
    assert {p.name: p.read_bytes() for p in run_dir.iterdir()} == PREVIOUS


def _limit(pid: int, name: str) -> tuple[str, str]:
    """Soft and hard value of one row of /proc/PID/limits."""
    for line in Path(f"/proc/{pid}/limits").read_text().splitlines():
        if line.startswith(name):
            return tuple(line[len(name):].split()[:2])
    raise KeyError(name)


def test_the_translator_runs_under_fds_limits_in_its_own_process_group(tmp_path):
    """The driver starts the translator itself now: FD's time and memory limits must still apply."""
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    cmd = [sys.executable, str(REPO / "fast-downward.py"), "--translate-time-limit", "50s",
           "--translate-memory-limit", "4G", "--adversary", MAIN_THREAD_SPEC, DOMAIN, AIR_CARGO / "p06.pddl",
           "--search", "astar(lmcut())"]
    driver = subprocess.Popen(list(map(str, cmd)), cwd=run_dir, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while True:
            found = processes_of(run_dir, tmp_path)
            translator = [pid for pid, c in found.items() if "adversarial_translate" in c]
            if translator and search_running(run_dir, tmp_path):
                break
            assert time.monotonic() < deadline and driver.poll() is None, "the attack never started"
            time.sleep(0.05)
        pid = translator[0]
        assert _limit(pid, "Max cpu time") == ("50", "51")
        assert _limit(pid, "Max address space") == (str(4 * 1024 ** 3),) * 2
        assert os.getpgid(pid) == pid != os.getpgid(driver.pid)
    finally:
        driver.send_signal(signal.SIGTERM)
        driver.communicate(timeout=60)
    assert driver.returncode == signal_exit_code(signal.SIGTERM)
