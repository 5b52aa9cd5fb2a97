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
A question's CPU limit is a deadline the searches look at (the answer is FD's out-of-time code, and the
process goes on), with RLIMIT_CPU a second later as a backstop (SIGXCPU ends it, as it ends a call of its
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

RLIMIT_MARGIN_S = 1  # RLIMIT_CPU's backstop after a question's own CPU deadline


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
    """At most `seconds` more CPU for this question, in whole seconds of the process's CPU as RLIMIT_CPU counts
    them (None: no limit beyond the hard one). The searches stop themselves there (search.set_cpu_deadline)
    and the server goes on; RLIMIT_CPU, a second later, ends the process should one BDD operation run past
    it. Rounding up as RLIMIT_CPU does keeps the caps as they were: floortile p03-4-3-2's first question
    (the whole task's distances) takes the symbolic search about 2.5 CPU s in a race capped at 2, and
    timed out at an exact 2 s deadline."""
    from .search import set_cpu_deadline  # here, not above: dd is imported once there is a task
    _, hard = resource.getrlimit(resource.RLIMIT_CPU)
    soft = hard
    deadline = None
    if seconds is not None:
        deadline = math.ceil(time.process_time() + max(1.0, seconds))
        soft = deadline + RLIMIT_MARGIN_S
        if hard != resource.RLIM_INFINITY:
            soft = min(soft, hard)
    set_cpu_deadline(deadline)
    resource.setrlimit(resource.RLIMIT_CPU, (soft, hard))
