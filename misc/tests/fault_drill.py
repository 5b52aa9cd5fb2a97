"""A fault drill: start a real attack through ./fast-downward.py, signal the driver once the oracle's
`downward` processes run, and count what the run leaves behind.

Shared by test_signals.py and by the before/after measurement of the reliability note
(`python misc/tests/fault_drill.py REPO [SIGNAL]` runs it against any checkout with a .venv).
Everything is read from /proc, so it needs Linux, and no timing is asserted beyond generous bounds.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

# Previous outputs in the run directory: a signalled run must leave them byte-identical.
PREVIOUS = {"output.sas": b"previous output.sas\n", "adversary.json": b"{\"previous\": true}\n"}


@dataclass
class DrillResult:
    returncode: int | None
    stdout: str
    stderr: str
    orphans: list[str] = field(default_factory=list)  # command lines of processes left running
    temp_at_exit: list[str] = field(default_factory=list)  # the oracle's temp dirs as the driver ended
    temp_entries: list[str] = field(default_factory=list)  # whatever is left in the run's TMPDIR at last
    clobbered: list[str] = field(default_factory=list)  # previous outputs changed or gone
    new_files: list[str] = field(default_factory=list)  # files the run left in its directory

    def counts(self) -> dict[str, int]:
        return {"orphans": len(self.orphans), "temp_dirs_at_exit": len(self.temp_at_exit),
                "temp_dirs": len(self.temp_entries),
                "clobbered": len(self.clobbered), "new_files": len(self.new_files),
                "tracebacks": (self.stdout + self.stderr).count("Traceback")}


def processes_of(run_dir: Path, marker: Path) -> dict[int, str]:
    """Live processes (not zombies) working in `run_dir` or naming `marker` on their command line."""
    found: dict[int, str] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            cmdline = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            cwd = os.readlink(f"/proc/{entry}/cwd")
        except OSError:
            continue  # gone meanwhile, or a zombie
        if cmdline and (cwd == str(run_dir) or str(marker) in cmdline):
            found[int(entry)] = cmdline.strip()
    return found


def search_running(run_dir: Path, marker: Path) -> bool:
    """Does one of the run's processes execute FD's `downward` binary for an oracle call? (Not the
    planner check when the SPEC is read: that call writes its plan under adversary-planner-check-*.)"""
    return any(cmdline.split(" ", 1)[0].endswith("/downward") and "adversary-oracle-" in cmdline
               for cmdline in processes_of(run_dir, marker).values())


def _wait_for(condition, timeout: float, step: float = 0.05) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(step)
    return condition()


def drill(repo: Path, workdir: Path, signum: int, spec: str, problem: str = "p06.pddl",
          settle_s: float = 2.0, linger_s: float = 90.0) -> DrillResult:
    """Run `--adversary spec` on air-cargo `problem` in workdir/run, signal the driver, count leftovers.

    Orphans are given `linger_s` to finish (and to clobber outputs, as they did before the fix) before
    the files are compared; whatever still runs then is killed by pid, so a drill never leaves any."""
    python = repo / ".venv" / "bin" / "python"
    run_dir, tmpdir = workdir / "run", workdir / "tmp"
    run_dir.mkdir(parents=True)
    tmpdir.mkdir()
    for name, data in PREVIOUS.items():
        (run_dir / name).write_bytes(data)
    before = set(os.listdir(run_dir))
    air_cargo = repo / "examples" / "air-cargo"
    cmd = [str(python), str(repo / "fast-downward.py"), "--adversary", spec,
           str(air_cargo / "domain.pddl"), str(air_cargo / problem), "--search", "astar(lmcut())"]
    env = dict(os.environ, TMPDIR=str(tmpdir))
    log, errors = workdir / "stdout.txt", workdir / "stderr.txt"
    with open(log, "wb") as out, open(errors, "wb") as err:
        driver = subprocess.Popen(cmd, cwd=run_dir, env=env, stdout=out, stderr=err)
    try:
        # The attack has started when the oracle's `downward` runs.
        started = _wait_for(lambda: search_running(run_dir, tmpdir), 120)
        if not started:
            raise RuntimeError(f"the attack never started: {log.read_text()[-2000:]}")
        driver.send_signal(signum)
        returncode: int | None = driver.wait(timeout=60)
    except subprocess.TimeoutExpired:
        returncode = None
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()
    _wait_for(lambda: not processes_of(run_dir, tmpdir), settle_s)
    orphans = sorted(processes_of(run_dir, tmpdir).values())
    temp_at_exit = sorted(str(p.relative_to(tmpdir)) for p in tmpdir.rglob("adversary-oracle-*"))
    if orphans:  # before the fix: let them run on, as they would, then end what is left
        _wait_for(lambda: not processes_of(run_dir, tmpdir), linger_s, step=0.5)
        for pid in processes_of(run_dir, tmpdir):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    clobbered = [name for name, data in PREVIOUS.items()
                 if not (run_dir / name).is_file() or (run_dir / name).read_bytes() != data]
    return DrillResult(returncode, log.read_text(errors="replace"), errors.read_text(errors="replace"),
                       orphans=orphans, temp_at_exit=temp_at_exit,
                       temp_entries=sorted(str(p.relative_to(tmpdir)) for p in tmpdir.rglob("*")),
                       clobbered=clobbered,
                       new_files=sorted(set(os.listdir(run_dir)) - before))


# The two drills: the oracle's thread pool (bruteforce, 2 jobs) and one call at a time in the main thread (exact).
POOL_SPEC = "k=4,method=bruteforce,jobs=2"
MAIN_THREAD_SPEC = "k=2,method=exact"


def main() -> None:
    import tempfile

    repo = Path(sys.argv[1]).resolve()
    names = sys.argv[2:] or ["SIGTERM", "SIGINT"]
    for name in names:
        for spec in (POOL_SPEC, MAIN_THREAD_SPEC):
            with tempfile.TemporaryDirectory(prefix="fault-drill-") as workdir:
                result = drill(repo, Path(workdir), getattr(signal, name), spec)
                print(json.dumps({"signal": name, "spec": spec, "returncode": result.returncode,
                                  **result.counts(), "stderr_tail": result.stderr.strip().splitlines()[-1:],
                                  "detail": {k: v for k, v in asdict(result).items()
                                             if k in ("orphans", "temp_at_exit", "temp_entries", "clobbered", "new_files")}}))


if __name__ == "__main__":
    main()
