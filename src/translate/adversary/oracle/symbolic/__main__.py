"""`python -m adversarial_translate.adversary.oracle.symbolic --search "symbolic(bound=N)" --internal-plan-file P`:
the SAS task on stdin, the plan file and exit code as FD's search binary writes them.

The oracle adds `--removed I,J,... --layers DIR`: the task on stdin is then the whole task, the plan must
avoid operators I, J, ..., and DIR holds (or receives, from the first call) the whole task's goal
distances (distances.py), with which the search is an A* (astar.py) instead of the bidirectional search
(search.py)."""

from __future__ import annotations

import argparse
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
    parser.add_argument("--removed", default="", help="operator indices the plan must avoid, comma-separated (@FILE: in FILE)")
    parser.add_argument("--layers", type=Path, default=None, help="where the whole task's goal distances are kept")
    args = parser.parse_args(argv)
    try:
        listed = Path(args.removed[1:]).read_text() if args.removed.startswith("@") else args.removed
        removed = frozenset(int(index) for index in listed.split(",") if index.strip())
    except (OSError, ValueError):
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
    from .distances import BACKWARD_S, DistanceStore, exhaust
    from .search import Search

    def report(lower: float) -> None:
        print(f"[t={time.monotonic() - start:.3f}s] f = {lower:g}", flush=True)

    try:
        encoding = Encoding(task)
        store = DistanceStore(args.layers, encoding) if args.layers else None
        layers = store.stored() if store else None
        search = None
        if layers is False:  # the first call: the distances for every call, from the whole task's search
            whole = not removed and bound == math.inf
            search = Search(encoding, report=report if whole else lambda lower: None)
            try:
                layers = exhaust(search, BACKWARD_S)
            except (MemoryError, ValueError):  # the node limit or CUDD's cap: the call fails as it would have
                store.save(None)
                raise
            store.save(layers)
            if not whole:
                search = None
        if isinstance(layers, list):
            outcome = AStar(encoding, layers, removed, bound=bound, report=report).run()
        else:
            outcome = (search or Search(encoding, removed, bound=bound, report=report)).run()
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


if __name__ == "__main__":
    sys.exit(main())
