"""`python -m adversarial_translate.adversary.oracle.symbolic --search "symbolic(bound=N)" --internal-plan-file P`:
the SAS task on stdin, the plan file and exit code as FD's search binary writes them.

The oracle adds `--removed I,J,... --layers DIR`: the task on stdin is then the whole task, the plan must
avoid operators I, J, ..., and DIR holds (or receives, from the first call) the whole task's goal
distances, with which the search is an A* (astar.py) instead of the bidirectional search (search.py)."""

from __future__ import annotations

import argparse
import fcntl
import hashlib
import math
import re
import sys
import time
from pathlib import Path

from ....errors import code
from . import sas_text

_BOUND = re.compile(r"bound\s*=\s*(\d+)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="symbolic", description=__doc__)
    parser.add_argument("--search", default="symbolic()")
    parser.add_argument("--internal-plan-file", default="sas_plan")
    parser.add_argument("--removed", default="", help="operator indices the plan must avoid, comma-separated")
    parser.add_argument("--layers", type=Path, default=None, help="where the whole task's goal distances are kept")
    args = parser.parse_args(argv)
    try:
        removed = frozenset(int(index) for index in args.removed.split(",") if index.strip())
    except ValueError:
        print(f"symbolic: --removed {args.removed!r}: expected operator indices", file=sys.stderr)
        return code("SEARCH_INPUT_ERROR")
    if not args.search.strip().startswith("symbolic("):
        print(f"symbolic: unknown search {args.search!r}", file=sys.stderr)
        return code("SEARCH_INPUT_ERROR")
    bound_match = _BOUND.search(args.search)
    bound = float(bound_match.group(1)) if bound_match else math.inf
    start = time.monotonic()
    try:
        task = sas_text.read(sys.stdin.read())
    except sas_text.Unsupported as why:
        print(f"symbolic: unsupported: {why}", file=sys.stderr)
        return code("SEARCH_UNSUPPORTED")
    except (ValueError, StopIteration, IndexError) as why:
        print(f"symbolic: cannot read the SAS task: {why}", file=sys.stderr)
        return code("SEARCH_INPUT_ERROR")
    from .encoding import Encoding, out_of_memory  # dd is imported only for a task it can search
    from .astar import AStar
    from .search import Search

    def report(lower: float) -> None:
        print(f"[t={time.monotonic() - start:.3f}s] f = {lower:g}", flush=True)

    try:
        encoding = Encoding(task)
        layers = _goal_distances(args.layers, encoding) if args.layers else None
        if layers is not None:
            outcome = AStar(encoding, layers, removed, bound=bound, report=report).run()
        else:
            outcome = Search(encoding, removed, bound=bound, report=report).run()
    except MemoryError:
        print("symbolic: out of memory", file=sys.stderr)
        return code("SEARCH_OUT_OF_MEMORY")
    except ValueError as why:
        if not out_of_memory(why):
            raise
        print("symbolic: out of memory (CUDD's cap)", file=sys.stderr)
        return code("SEARCH_OUT_OF_MEMORY")
    if outcome.cost == math.inf:
        print("Completely explored state space -- no solution!" if outcome.proved_unsolvable
              else f"No solution cheaper than the bound {bound:g}")
        return code("SEARCH_UNSOLVABLE" if outcome.proved_unsolvable else "SEARCH_UNSOLVABLE_WITHIN_BOUND")
    names = [task.operators[index].name for index in outcome.plan]
    text = "".join(f"({name})\n" for name in names) + f"; cost = {outcome.cost:g} (general cost)\n"
    Path(args.internal_plan_file).write_text(text)
    print(f"Solution found! Plan length: {len(names)}, cost {outcome.cost:g}")
    return code("SUCCESS")


# CPU seconds the first call spends on the whole task's backward search before it gives up on it (and
# every later call uses the bidirectional search): floortile p01-4-3-2 takes 1.2 s, hiking ptesting-2-4-3
# 1.3 s; data-network p01 does not end within 5 s (and its questions take 0.3 s each without A*).
LAYERS_S = 2.0


def _goal_distances(directory: Path, encoding):
    """The stored goal distances, computed and stored by whichever call comes first (the others wait on
    the lock); None where the backward search did not end within LAYERS_S."""
    from . import astar
    from .encoding import out_of_memory

    # The encoding decides variables no operator writes by the initial state: a call from another initial
    # state (the online loop's) with other such values has other distances, kept apart.
    static = ",".join(f"{var}={encoding.static_value(var)}" for var in sorted(encoding.static))
    directory = directory / hashlib.sha1(static.encode()).hexdigest()[:16]
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / "lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        layers = astar.load(directory, encoding)
        if layers is False:
            try:
                layers = astar.goal_distances(encoding, LAYERS_S)
            except ValueError as why:  # CUDD's memory cap: as if it had not ended
                if not out_of_memory(why):
                    raise
                layers = None
            astar.store(directory, layers, encoding)
        return layers


if __name__ == "__main__":
    sys.exit(main())
