"""The symbolic search's questions, answered by servers that stay up between calls (symbolic/serve.py).

An attack asks one task many questions; a symbolic call of its own spends most of a cheap question
starting (0.73 s on floortile p01-4-3-2, of which its A* took 0.09 s). An oracle keeps a few servers
(one per question asked at once) that read the whole task once. A question that runs out of its CPU cap
is answered "out of time" by the server, which stays up (symbolic/serve.py); one that runs out of time, is
stopped or fails ends its server; the next question starts another, which reads the stored distances.
"""

from __future__ import annotations

import contextlib
import json
import queue
import threading
import time
from typing import AbstractSet, Sequence

from ...errors import code
from .processes import LIVE, BinaryRun, outgrown

# how often a question waiting for its server looks at its stop flag and memory window: a race waits for its
# losers to end, and FD's calls end at once (their watcher waits on the flag itself)
SERVER_POLL_S = 0.01


class _Server:
    """One server process and the lines it has printed (read by a thread, so a wait can time out)."""

    def __init__(self, process) -> None:
        self.process = process
        self.lines: queue.Queue[str | None] = queue.Queue()
        self.cpu = 0.0  # its CPU seconds, as it last said
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.process.stdout:
            self.lines.put(line)
        self.lines.put(None)
        self.process.stdout.close()

    def send(self, text: str) -> bool:
        try:
            self.process.stdin.write(text)
            self.process.stdin.flush()
            return True
        except (BrokenPipeError, OSError, ValueError):
            return False

    def send_behind(self, text: str) -> None:
        """`send` from a thread of its own, so the caller can wait for the reply and be stopped meanwhile: a
        server still starting reads a large task slowly, and a race's loser blocked in the write ended only
        once it had read it all (data-network p02: the race decided at 0.18 s, its symbolic loser ended at
        0.31-0.40 s, and the race waits for its losers). Ending the server breaks the pipe, which ends the write."""
        threading.Thread(target=self.send, args=(text,), daemon=True).start()


class SymbolicServers:
    """Servers of one task (`text`, the whole task) for the command `command` (`--serve --layers DIR`)."""

    def __init__(self, command: Sequence[str], text: str) -> None:
        self.command, self.text = list(command), text
        self._idle: list[_Server] = []
        self._live: set[_Server] = set()
        self._lock = threading.Lock()

    def ask(self, removed: AbstractSet[int], bound: float | None, plan_file: str, limit: float | None,
            cancel: threading.Event | None = None, cpu_limit: float | None = None) -> BinaryRun:
        """One question, answered as FD's search binary would (exit code, log, error line); exit code None
        if it ran out of `limit` wall-clock seconds, `stopped` if `cancel` was set."""
        start = time.monotonic()
        deadline = None if limit is None else start + limit + 0.5
        server, log = self._take(), []
        if server is None:  # starting one
            server = self._start()
            if server is None:
                return BinaryRun(None, "", "", 0.0, stopped=True)
            reply, run = self._reply(server, deadline, cancel, log, start)
            if run is not None:
                return run
            if "ready" not in reply:
                self._end(server)
                return BinaryRun(reply["code"], "", reply.get("error", ""), time.monotonic() - start)
        request = {"removed": sorted(removed), "bound": None if bound is None else int(bound),
                   "plan_file": plan_file, "cpu_limit": cpu_limit}
        if not server.send(json.dumps(request) + "\n"):
            return self._died(server, log, start)
        reply, run = self._reply(server, deadline, cancel, log, start)
        if run is not None:
            return run
        log.append(reply.get("message", ""))
        if server.process.poll() is None and reply["code"] != code("SEARCH_OUT_OF_MEMORY"):
            with self._lock:
                self._idle.append(server)
        else:  # a server that ran out of memory ends (a fresh BDD manager for the next question)
            self._end(server)
        return BinaryRun(reply["code"], "\n".join(log), reply.get("error", ""), time.monotonic() - start)

    def live_cpu(self) -> float:
        """CPU seconds of the servers still running (those ended are counted by os.times already)."""
        with self._lock:
            return sum(server.cpu for server in self._live)

    def close(self) -> None:
        with self._lock:
            servers, self._idle = list(self._live), []
        for server in servers:
            self._end(server)

    def _take(self) -> _Server | None:
        with self._lock:
            return self._idle.pop() if self._idle else None

    def _start(self) -> _Server | None:
        process = LIVE.start(self.command)
        if process is None:
            return None
        server = _Server(process)
        with self._lock:
            self._live.add(server)
        server.send_behind(f"{len(self.text)}\n{self.text}")  # the reply ("ready") comes after it is read
        return server

    def _reply(self, server: _Server, deadline: float | None, cancel: threading.Event | None,
               log: list[str], start: float) -> tuple[dict, BinaryRun | None]:
        """The server's next JSON line (log lines before it go to `log`), or the run that ended without one."""
        while True:
            wait = SERVER_POLL_S if cancel is not None else None
            if deadline is not None:
                left = deadline - time.monotonic()
                if left <= 0:
                    self._end(server)
                    return {}, BinaryRun(None, "\n".join(log), "", time.monotonic() - start)
                wait = left if wait is None else min(wait, left)
            try:
                line = server.lines.get(timeout=wait)
            except queue.Empty:
                if cancel is not None and cancel.is_set():
                    self._end(server)
                    return {}, BinaryRun(None, "", "", time.monotonic() - start, stopped=True)
                if outgrown(cancel, server.process.pid):  # a race's memory window: the server ends
                    self._end(server)
                    return {}, BinaryRun(code("SEARCH_OUT_OF_MEMORY"), "\n".join(log), "outgrew its memory window",
                                         time.monotonic() - start)
                continue
            if line is None:
                return {}, self._died(server, log, start)
            if line.startswith("{"):
                reply = json.loads(line)
                server.cpu = reply.get("cpu", server.cpu)
                return reply, None
            log.append(line.rstrip("\n"))

    def _died(self, server: _Server, log: list[str], start: float) -> BinaryRun:
        """The server ended in a question (SIGXCPU, the backstop past a CPU cap; a crash): its exit code and last words."""
        server.process.wait()
        error = ""
        with contextlib.suppress(OSError, ValueError):
            error = server.process.stderr.read()
        self._end(server)
        return BinaryRun(server.process.returncode, "\n".join(log), error, time.monotonic() - start)

    def _end(self, server: _Server) -> None:
        with self._lock:
            self._live.discard(server)
            if server in self._idle:
                self._idle.remove(server)
        process = server.process
        with contextlib.suppress(OSError):
            process.kill()
        process.wait()
        for pipe in (process.stdin, process.stderr):
            with contextlib.suppress(OSError, ValueError):
                pipe.close()
        LIVE.finish(process)

