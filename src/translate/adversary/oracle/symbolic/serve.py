"""`--serve`: one process answers an attack's questions on one task, one after another.

A call of its own pays before its search starts: on floortile p01-4-3-2 (compiled) 0.26 s to import dd and
its modules, 0.13 s to load the goal distances, more to read and encode the task, of a 0.73 s call whose
A* took 0.09 s. A server pays that once (oracle/symbolic_servers.py starts and feeds it).

The protocol, over stdin and stdout, one line each:
- in: the task's length in characters, then the SAS task; out: {"ready": true, "cpu": S} or
  {"code": C, "error": "..."} (then the process ends);
- in: {"removed": [I, ...], "bound": B or null, "plan_file": P, "cpu_limit": S or null}; out: the
  search's "f = N" lines as they come, then {"code": C, "message": "...", "error": "...", "cpu": S},
  C being FD's exit code and S this process's CPU seconds so far.
A question's CPU limit is this process's RLIMIT_CPU (SIGXCPU at the limit ends it, as it ends a call of its
own). After running out of memory the process answers and ends, so the next question gets a fresh BDD manager.
"""

from __future__ import annotations

import json
import math
import resource
import time
from pathlib import Path
from typing import TextIO

from ....errors import code


def serve(stdin: TextIO, stdout: TextIO, layers_dir: Path | None) -> int:
    """Answer questions until stdin closes; the exit code FD's search would give for a task it cannot read."""

    def send(message: dict) -> None:
        stdout.write(json.dumps(message) + "\n")
        stdout.flush()

    from .questions import Answer, load  # dd: imported once there is a task
    length = stdin.readline()
    questions = load(stdin.read(int(length)) if length.strip().isdigit() else "", layers_dir,
                     lambda line: (stdout.write(line + "\n"), stdout.flush()))
    if isinstance(questions, Answer):
        send({"code": questions.code, "error": questions.error})
        return questions.code
    send({"ready": True, "cpu": time.process_time()})
    for line in stdin:
        if not line.strip():
            continue
        request = json.loads(line)
        _limit_cpu(request.get("cpu_limit"))
        bound = math.inf if request.get("bound") is None else float(request["bound"])
        answer = questions.answer(frozenset(request["removed"]), bound, Path(request["plan_file"]))
        _limit_cpu(None)
        send({"code": answer.code, "message": answer.message, "error": answer.error, "cpu": time.process_time()})
        if answer.code == code("SEARCH_OUT_OF_MEMORY"):
            return answer.code
    return code("SUCCESS")


def _limit_cpu(seconds: float | None) -> None:
    """At most `seconds` more CPU for this process (None: no limit beyond the hard one)."""
    _, hard = resource.getrlimit(resource.RLIMIT_CPU)
    soft = hard
    if seconds is not None:
        soft = math.ceil(time.process_time() + max(1.0, seconds))
        if hard != resource.RLIM_INFINITY:
            soft = min(soft, hard)
    resource.setrlimit(resource.RLIMIT_CPU, (soft, hard))
