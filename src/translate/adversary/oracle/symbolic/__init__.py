"""`planner=symbolic`: an optimal search over sets of states held as BDDs (CUDD, through `dd`).

Explicit A* stores every state it expands; on floortile-opt14 p01-4-3-2 FD's astar(lmcut()) takes
17 s for the optimum, and blind A* fills 4 GB before it. A uniform-cost search that expands whole
cost layers as BDDs, from the goal backwards and from the initial state forwards, keeps those
layers in a few thousand nodes (Torralba et al.'s symbolic Stackelberg planner, our peer, rests on
the same idea). It runs as a child process that speaks the search binary's protocol (the SAS task on
stdin, `--search symbolic(bound=N)`, `--internal-plan-file`, FD's exit codes, "f = N" lines), so the
oracle calls, limits and races it as it does FD's searches.
"""

from __future__ import annotations

import importlib.util
import sys

MODULE = __name__  # run as `python -m` this package
SEARCH_NAME = "symbolic"


def available() -> bool:
    """Whether `dd` with its CUDD binding is installed (wheels exist for CPython >= 3.11)."""
    try:
        return importlib.util.find_spec("dd.cudd") is not None
    except ImportError:
        return False


def command() -> tuple[str, ...]:
    """How the oracle starts a call (before the search arguments)."""
    return (sys.executable, "-m", MODULE)
