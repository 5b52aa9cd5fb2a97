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

import importlib.machinery
import importlib.util
import sys
from functools import lru_cache
from pathlib import Path

MODULE = __name__  # run as `python -m` this package
SEARCH_NAME = "symbolic"


@lru_cache(maxsize=1)
def available() -> bool:
    """Whether `dd` with its CUDD binding is installed (wheels exist for CPython >= 3.11). Looked up
    without importing it: importing dd takes 0.2 s, and only the search's own process needs it."""
    spec = importlib.util.find_spec("dd")
    if spec is None or not spec.submodule_search_locations:
        return False
    return any((Path(folder) / f"cudd{suffix}").is_file()
               for folder in spec.submodule_search_locations for suffix in importlib.machinery.EXTENSION_SUFFIXES)


def command() -> tuple[str, ...]:
    """How the oracle starts a call (before the search arguments)."""
    return (sys.executable, "-m", MODULE)
