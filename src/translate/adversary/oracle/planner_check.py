"""Ask Fast Downward, before an attack starts, whether it accepts a search configuration.

A planner string FD rejects (`astar(foo())`, an unbalanced bracket, a missing mandatory option)
would otherwise surface only as failed calls in the middle of an attack, where it looked like
"no plan". FD's search binary parses its options before it reads the task, so one call on a
one-variable task whose goal already holds answers in milliseconds; answers are cached per
process.
"""

from __future__ import annotations

import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

from ... import fd_install
from ...errors import code

# A SAS task (FD's output.sas format, version 3) with one variable, no operators, goal true at start.
TRIVIAL_TASK = """begin_version
3
end_version
begin_metric
0
end_metric
1
begin_variable
var0
-1
2
Atom ok()
NegatedAtom ok()
end_variable
0
begin_state
0
end_state
begin_goal
1
0 0
end_goal
0
0
"""
CHECK_TIMEOUT_S = 30.0
_NOISE = ("Usage error occurred.", "Peak memory:", "Remove intermediate file", "search exit code")


@lru_cache(maxsize=64)
def rejection(search_args: tuple[str, ...]) -> str | None:
    """None when FD's search accepts these options, else FD's reason in one line."""
    with tempfile.TemporaryDirectory(prefix="adversary-planner-check-") as folder:
        plan = Path(folder) / "plan"
        try:
            done = subprocess.run([str(fd_install.search_binary()), *search_args, "--internal-plan-file", str(plan)],
                                  input=TRIVIAL_TASK, capture_output=True, text=True, timeout=CHECK_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return None  # it parsed its options and is busy searching: accepted
    if done.returncode in (code("SUCCESS"), code("SEARCH_UNSOLVED_INCOMPLETE")):
        return None
    lines = [line.strip() for line in (done.stdout + "\n" + done.stderr).splitlines()
             if line.strip() and not line.strip().startswith(_NOISE)]
    reason = lines[-1] if lines else f"exit code {done.returncode}"
    return f"{reason} (FD's search exit code {done.returncode})"
