"""Run an external planner's shell command (the ``planner`` command of its runs) and time it the way FD's
driver times itself, so that time ratios mean the same for every planner.

    python run_external.py COMMAND

Runs COMMAND with /bin/sh, its stderr joined to its stdout (a planner's log on stderr is not an error of the
run), then prints ``External planner time: X.XXs``: the CPU time of the command and its descendants, as FD's
``Planner time`` is (lab's own clock polls once a second). Exits with the command's code, 128 + N if signal N
ended it.
"""

from __future__ import annotations

import os
import subprocess
import sys


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: run_external.py COMMAND", flush=True)
        return 2
    done = subprocess.run(["/bin/sh", "-c", args[0]], stderr=subprocess.STDOUT)
    times = os.times()
    print(f"External planner time: {times.children_user + times.children_system:.2f}s", flush=True)
    return done.returncode if done.returncode >= 0 else 128 - done.returncode


if __name__ == "__main__":
    raise SystemExit(main())
