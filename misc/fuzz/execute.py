"""Running one entry point: forked in-process (fast) or as a subprocess (exactly as a user would).

In-process means a fork of this process, which has imported every entry point already: the
child changes into the case's directory, points fds 1 and 2 at files, calls `main(argv)` and
ends with the exit status Python would give (SystemExit's code, 1 and a traceback for anything
else). A fork, not a call, because the translator ends with `os._exit` and FD's modules keep
global state; the child's process group is killed after it ends, so no helper outlives a case.
"""

from __future__ import annotations

import importlib
import io
import logging
import os
import resource
import select
import signal
import subprocess
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from .cases import ENTRY, SCRIPT

MEMORY_LIMIT = 3 << 30  # bytes of address space per case, so a runaway input cannot take the machine
ENV = {"MPLBACKEND": "Agg", "PYTHONHASHSEED": "0"}


@dataclass
class Result:
    code: int | None  # None: killed after the timeout
    stdout: str
    stderr: str
    seconds: float


def preload() -> None:
    """Import every entry point (and matplotlib) once, so each fork starts warm."""
    for target in ENTRY.values():
        importlib.import_module(target.split(":")[0])
    import maze_attack.plots  # noqa: F401  (matplotlib: half a second per case otherwise)
    import adversarial_translate.adversary.methods as methods
    for name in methods.METHOD_NAMES:
        methods.method_class(name)


def _entry(target: str):
    module, _, function = ENTRY[target].partition(":")
    return getattr(importlib.import_module(module), function)


def _program(target: str) -> str:
    """sys.argv[0] as the subprocess would have it (FD's driver names itself after it)."""
    script = SCRIPT[target][-1]
    if script.endswith(".py"):
        return script
    return str(Path(importlib.import_module(script).__file__).with_name("__main__.py"))


def _exit_status(error: SystemExit) -> int:
    """What the interpreter would exit with for this SystemExit (a message is printed, status 1)."""
    if error.code is None:
        return 0
    if isinstance(error.code, int):
        return error.code & 0xFF
    print(error.code, file=sys.stderr)
    return 1


def _child(target: str, argv: list[str], cwd: Path, env: dict[str, str]) -> None:
    """Runs in the fork; never returns."""
    status = 1
    try:
        os.setpgid(0, 0)
        os.chdir(cwd)
        os.environ.update(env)
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        for fd, path in ((1, _capture(cwd, "stdout")), (2, _capture(cwd, "stderr"))):
            handle = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(handle, fd)
            os.close(handle)
        # Fresh streams on fds 1 and 2 (the parent's may be pytest's capture objects), as a new
        # interpreter would have them, and no logging handlers left over from the parent.
        sys.stdout = sys.__stdout__ = io.TextIOWrapper(io.FileIO(1, "w", closefd=False), encoding="utf-8")
        sys.stderr = sys.__stderr__ = io.TextIOWrapper(io.FileIO(2, "w", closefd=False), encoding="utf-8",
                                                       errors="backslashreplace", line_buffering=True)
        sys.stdin = sys.__stdin__ = io.TextIOWrapper(io.FileIO(0, "r", closefd=False), encoding="utf-8")
        logging.root.handlers.clear()
        logging.root.setLevel(logging.WARNING)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        sys.argv = [_program(target), *argv]
        try:
            _entry(target)(argv)
            status = 0
        except SystemExit as error:
            status = _exit_status(error)
        except BaseException:  # noqa: BLE001 (what an uncaught exception looks like to a user)
            traceback.print_exc()
            status = 1
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(status)


def _capture(cwd: Path, stream: str) -> Path:
    """Where a run's stdout or stderr goes: beside its directory, so the run never sees the file."""
    return cwd.with_name(f"{cwd.name}.{stream}")


def _kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _read(path: Path) -> str:
    try:
        return path.read_bytes().decode(errors="replace")
    except OSError:
        return ""


def run_inprocess(target: str, argv: list[str], cwd: Path, timeout: float,
                  env: dict[str, str] | None = None) -> Result:
    """`main(argv)` of the target in a fork, in `cwd`; stdout and stderr captured."""
    sys.stdout.flush()
    sys.stderr.flush()
    start = time.monotonic()
    pid = os.fork()
    if pid == 0:
        _child(target, argv, cwd, {**ENV, **(env or {})})
    try:
        os.setpgid(pid, pid)  # also here, so killpg works even before the child got to it
    except OSError:
        pass
    status = _wait(pid, timeout)
    _kill_group(pid)
    seconds = time.monotonic() - start
    out, err = _capture(cwd, "stdout"), _capture(cwd, "stderr")
    result = Result(status, _read(out), _read(err), seconds)
    for path in (out, err):
        path.unlink(missing_ok=True)
    return result


def _wait(pid: int, timeout: float) -> int | None:
    """The child's exit status (negative: the signal that killed it), None after the timeout."""
    deadline = time.monotonic() + timeout
    handle = os.pidfd_open(pid)
    try:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                _kill_group(pid)
                os.waitpid(pid, 0)
                return None
            ready, _, _ = select.select([handle], [], [], left)
            if ready:
                _, status = os.waitpid(pid, 0)
                return os.waitstatus_to_exitcode(status)
    finally:
        os.close(handle)


def run_subprocess(target: str, argv: list[str], cwd: Path, timeout: float,
                   env: dict[str, str] | None = None) -> Result:
    """The target's script (or `python -m`) in a new session, in `cwd`."""
    start = time.monotonic()
    command = [sys.executable, *SCRIPT[target], *argv]
    out_path, err_path = _capture(cwd, "stdout"), _capture(cwd, "stderr")
    with open(out_path, "wb") as out, open(err_path, "wb") as err:
        process = subprocess.Popen(command, cwd=cwd, stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                                   env={**os.environ, **ENV, **(env or {})}, start_new_session=True)
        try:
            status: int | None = process.wait(timeout)
        except subprocess.TimeoutExpired:
            status = None
        _kill_group(process.pid)
        process.wait()
    result = Result(status, _read(out_path), _read(err_path), time.monotonic() - start)
    for path in (out_path, err_path):
        path.unlink(missing_ok=True)
    return result
