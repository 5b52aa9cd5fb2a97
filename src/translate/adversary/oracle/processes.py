"""Every child process the oracle starts, in one place: so a signal handler can end them all.

A planner call is one process (FD's search binary, or our symbolic search); a symbolic server
(symbolic_servers.py) is one process for many calls. All start here and are registered until reaped.
"""

from __future__ import annotations

import contextlib
import os
import resource
import shutil
import subprocess
import threading
import time
from dataclasses import dataclass

CANCEL_POLL_S = 0.05  # how often a cancellable call looks at its flag

@dataclass(frozen=True)
class BinaryRun:
    """One run of FD's search binary; exit_code None: it ran out of time or was stopped."""

    exit_code: int | None
    stdout: str
    stderr: str
    seconds: float
    stopped: bool = False


class SharedWindow:
    """The resident MB a race's later candidates may hold together (portfolio.RACE_MEMORY_MB): when
    their sum is over it, the candidate that started last stops, so three searches at once do not hold
    three windows' worth. Each call reports its own process's MB when its watcher looks, and leaves
    (`release`) when it ends."""

    def __init__(self, limit_mb: float) -> None:
        self.limit_mb = limit_mb
        self._held: dict[int, float] = {}  # start rank -> MB at its last look
        self._lock = threading.Lock()

    def over(self, rank: int, mb: float) -> bool:
        """Record that the call of `rank` holds `mb`; whether it is the one to stop (it then leaves the
        window at once, so the others' next looks count without the memory it is about to free)."""
        with self._lock:
            self._held[rank] = mb
            stop = sum(self._held.values()) > self.limit_mb and rank == max(self._held)
            if stop:
                del self._held[rank]
            return stop

    def release(self, rank: int) -> None:
        with self._lock:
            self._held.pop(rank, None)


class CallStop(threading.Event):
    """A call's stop flag (set: the call ends, status skipped) with optional memory windows: a call
    whose process holds more than `memory_mb` resident, or that is the one to stop when a race's
    `shared` window is full (it started last, `rank`), is ended too, and answers "out of memory" (a
    race's candidate, portfolio.MEMORY_WINDOWS). The call's watcher looks every CANCEL_POLL_S."""

    def __init__(self, memory_mb: float | None = None, shared: SharedWindow | None = None,
                 rank: int = 0) -> None:
        super().__init__()
        self.memory_mb, self.shared, self.rank = memory_mb, shared, rank

    def outgrown(self, pid: int) -> bool:
        if self.memory_mb is None and self.shared is None:
            return False
        mb = resident_mb(pid)
        over_shared = self.shared is not None and self.shared.over(self.rank, mb)
        return over_shared or (self.memory_mb is not None and mb > self.memory_mb)

    def release(self) -> None:
        """The call has ended: it holds nothing of the shared window any more."""
        if self.shared is not None:
            self.shared.release(self.rank)


def outgrown(cancel: threading.Event | None, pid: int) -> bool:
    """Whether a call with this stop flag has outgrown its memory window (a plain Event has none)."""
    return isinstance(cancel, CallStop) and cancel.outgrown(pid)


def resident_mb(pid: int) -> float:
    """A process's resident memory in MB (VmRSS); 0 once it has ended."""
    with contextlib.suppress(OSError, ValueError):
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024
    return 0.0


class LiveCalls:
    """Every running child (FD's search, a symbolic call or server) and oracle temp directory of this
    process, so a signal handler can end them all (`stop_all`) before the translator exits, leaving no
    orphan behind."""

    def __init__(self) -> None:
        self.stopping = False
        self.processes: set[subprocess.Popen] = set()
        self.workdirs: set[str] = set()

    def start(self, cmd: list[str], cpu_limit: float | None = None) -> subprocess.Popen | None:
        """Popen for one planner call, with at most `cpu_limit` CPU seconds; None once stopping (no new
        call starts then)."""
        if self.stopping:
            return None
        process = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True)
        self.processes.add(process)
        if cpu_limit is not None:
            limit_cpu(process, cpu_limit)
        if self.stopping:  # a signal came while it started: the handler may have missed it
            process.kill()
        return process

    def finish(self, process: subprocess.Popen) -> None:
        """After a call (answered, timed out or failed): the process is gone and its pipes closed."""
        if process.poll() is None:
            process.kill()
            process.communicate()
        self.processes.discard(process)

    def stop_all(self, wait_s: float = 5.0) -> None:
        """Kill every call and reap it with waitpid, not Popen.wait: the handler may have interrupted
        the main thread inside Popen.wait, whose lock it then holds."""
        self.stopping = True
        processes = list(self.processes)
        for process in processes:
            with contextlib.suppress(OSError):
                process.kill()
        deadline = time.monotonic() + wait_s
        for process in processes:
            while time.monotonic() < deadline:
                try:
                    if os.waitpid(process.pid, os.WNOHANG)[0]:
                        break
                except ChildProcessError:
                    break  # reaped already
                time.sleep(0.01)
        for workdir in list(self.workdirs):
            shutil.rmtree(workdir, ignore_errors=True)


LIVE = LiveCalls()


def limit_cpu(process: subprocess.Popen, seconds: float) -> None:
    """RLIMIT_CPU on a started child (the CPU it used before counts too, so setting it just after the
    start is exact): an effort cap that does not shrink when other processes share the cores, as a
    wall-clock cap does. The child gets SIGXCPU at the soft limit (read as a timeout)."""
    soft = max(1, round(seconds))
    with contextlib.suppress(OSError, ValueError):  # the child has ended already
        resource.prlimit(process.pid, resource.RLIMIT_CPU, (soft, soft + 1))


def stop_all_calls() -> None:
    """End every planner call and remove every oracle temp directory: for a handler of SIGINT or
    SIGTERM that then ends the process (no new call starts after this)."""
    LIVE.stop_all()
