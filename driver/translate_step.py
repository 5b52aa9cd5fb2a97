"""Our translate component: FD's limits and process handling, our translator hook.

FD's driver calls `run_components.run_translate(args)`; with `--adversary` we substitute this
function, which runs `python -m adversarial_translate` under the translate time and memory
limits that FD computes, so the attack's time counts toward `--overall-time-limit`.

We start the translator ourselves rather than through FD's `call`, to stop it cleanly: it runs in
a process group of its own (a terminal's Ctrl-C reaches only the driver, which forwards it), with
a private TMPDIR; after it ends, anything left in its group is killed and the TMPDIR removed.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

from adversarial_translate import fd_install
from adversarial_translate.errors import code

from .arguments import AdversaryOptions
from .stopping import Interrupted

# How long the translator gets to end its planner calls after a signal before it is killed.
STOP_GRACE_S = 10.0


def report_path(options: AdversaryOptions, plan_file: Path) -> Path:
    return options.report if options.report is not None else Path(plan_file).parent / "adversary.json"


def _limits_in_child(time_limit: int | None, memory_limit: int | None) -> Callable[[], None] | None:
    """FD's CPU and address-space limits, set in the child before exec (FD's `limits` does the
    setting); a limit that cannot be set ends the child with FD's code for that failure."""
    if time_limit is None and memory_limit is None:
        return None
    limits = fd_install.driver_module("limits")
    failures = [(NotImplementedError, code("DRIVER_UNSUPPORTED")), (ValueError, code("DRIVER_INPUT_ERROR")),
                (OSError, code("DRIVER_CRITICAL_ERROR"))]
    steps = [("time", limits.set_time_limit, time_limit), ("memory", limits.set_memory_limit, memory_limit)]

    def set_limits() -> None:
        for what, set_limit, value in steps:
            try:
                set_limit(value)
            except Exception as error:
                exit_code = next((c for kind, c in failures if isinstance(error, kind)), failures[-1][1])
                os.write(2, f"Setting {what} limit failed: {error}\n".encode())
                os._exit(exit_code)
    return set_limits


def _collect(process: subprocess.Popen, chunks: list[bytes], timeout: float | None = None) -> bool:
    """Read the child's stderr into `chunks` until it closes; False if `timeout` passed first."""
    deadline = None if timeout is None else time.monotonic() + timeout
    descriptor = process.stderr.fileno()
    while True:
        wait = None if deadline is None else max(0.0, deadline - time.monotonic())
        if not select.select([descriptor], [], [], wait)[0]:
            return False
        data = os.read(descriptor, 65536)
        if not data:
            return True
        chunks.append(data)


def _end_group(process: subprocess.Popen) -> None:
    """Kill what is left of the translator's process group, then reap the translator. It is
    waited for without reaping first: while it is a zombie its pid, the group's id, is not reused."""
    if hasattr(os, "waitid"):
        os.waitid(os.P_PID, process.pid, os.WEXITED | os.WNOWAIT)
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(process.pid, signal.SIGKILL)
    process.wait()


def run_translator(cmd: list[str], time_limit: int | None, memory_limit: int | None) -> tuple[bytes, int]:
    """Run the translator as FD's `call` would (limits, stderr collected), in its own process group
    and TMPDIR; on `Interrupted`, forward the signal, give it STOP_GRACE_S, then kill the group."""
    call = fd_install.driver_module("call")
    call.print_call_settings("translator", cmd, None, time_limit, memory_limit)
    private_tmp = tempfile.mkdtemp(prefix="adversary-run-")
    chunks: list[bytes] = []
    try:
        sys.stdout.flush()
        process = subprocess.Popen(cmd, stderr=subprocess.PIPE, env=dict(os.environ, TMPDIR=private_tmp),
                                   start_new_session=True, preexec_fn=_limits_in_child(time_limit, memory_limit))
        try:
            _collect(process, chunks)
        except Interrupted as stop:
            with contextlib.suppress(ProcessLookupError):
                os.kill(process.pid, stop.signum)
            if not _collect(process, chunks, timeout=STOP_GRACE_S):
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.killpg(process.pid, signal.SIGKILL)
            sys.stderr.write(b"".join(chunks).decode(errors="replace"))
            raise
        finally:
            process.stderr.close()
            _end_group(process)
    finally:
        shutil.rmtree(private_tmp, ignore_errors=True)
    return b"".join(chunks), process.returncode


def make_run_translate(options: AdversaryOptions) -> Callable:
    limits = fd_install.driver_module("limits")

    def run_translate(args) -> tuple[int, bool]:
        logging.info("Running translator with adversary.")
        report = report_path(options, args.plan_file)
        if not report.parent.is_dir():
            print(f"adversary: the directory of the report {report} does not exist", file=sys.stderr)
            return code("DRIVER_INPUT_ERROR"), False
        time_limit = limits.get_time_limit(args.translate_time_limit, args.overall_time_limit)
        memory_limit = limits.get_memory_limit(args.translate_memory_limit, args.overall_memory_limit)
        cmd = [sys.executable, "-m", "adversarial_translate",
               "--adversary", options.spec.text,
               "--adversary-report", str(report),
               "--agent-search", json.dumps(list(args.search_options or []))]
        if time_limit is not None:
            cmd += ["--adversary-time-limit", str(time_limit)]
        if options.pddl_dir is not None:
            cmd += ["--adversary-pddl", str(options.pddl_dir)]
        if options.online:  # the execution loop writes the plan file (and removes older ones when it does)
            cmd += ["--adversary-plan-file", str(args.plan_file)]
            search_limit = limits.get_time_limit(args.search_time_limit, None)
            if search_limit is not None:
                cmd += ["--agent-time-limit", str(search_limit)]
        cmd += ["--", *map(str, args.translate_inputs), *map(str, args.translate_options)]
        stderr, returncode = run_translator(cmd, time_limit, memory_limit)
        if stderr:
            sys.stderr.write(stderr.decode(errors="replace"))
            sys.stderr.flush()
        if returncode == 0:
            return 0, True
        if returncode == 1:
            return code("TRANSLATE_CRITICAL_ERROR"), False
        return returncode, False

    return run_translate
