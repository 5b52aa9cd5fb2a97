"""`python -m adversarial_translate.adversary.oracle.symbolic --search "symbolic(bound=N)" --internal-plan-file P`:
the SAS task on stdin, the plan file and exit code as FD's search binary writes them.

The oracle adds `--removed I,J,... --layers DIR`: the task on stdin is then the whole task, the plan must
avoid operators I, J, ..., and DIR holds (or receives, from the first call) the whole task's goal
distances (distances.py), with which the search is an A* (astar.py) instead of the bidirectional search
(search.py). With `--serve` the process answers many questions on one task (serve.py)."""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

from ....errors import code

_BOUND = re.compile(r"bound\s*=\s*(\d+)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="symbolic", description=__doc__)
    parser.add_argument("--search", default="symbolic()")
    parser.add_argument("--internal-plan-file", default="sas_plan")
    parser.add_argument("--removed", default="", help="operator indices the plan must avoid, comma-separated (@FILE: in FILE)")
    parser.add_argument("--layers", type=Path, default=None, help="where the whole task's goal distances are kept")
    parser.add_argument("--serve", action="store_true", help="answer many questions on the task (serve.py)")
    args = parser.parse_args(argv)
    if args.serve:
        from .serve import serve
        return serve(sys.stdin, sys.stdout, args.layers)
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
    from .questions import Answer, load  # dd: imported once there is a question (not for --help, bad arguments)
    questions = load(sys.stdin.read(), args.layers, log=lambda line: print(line, flush=True))
    answer = questions if isinstance(questions, Answer) else questions.answer(removed, bound, Path(args.internal_plan_file))
    if answer.message:
        print(answer.message)
    if answer.error:
        print(answer.error, file=sys.stderr)
    return answer.code


def skip_networkx() -> None:
    """dd imports networkx if it can, for graph exports this search never makes: 0.1 s of the 0.13 s that
    importing dd takes, paid by every server and call. The search's own process imports nothing else that needs it
    (so only it does this, not a caller of main()), and None in sys.modules makes that import fail as if it were
    not installed (dd then goes on without it)."""
    sys.modules.setdefault("networkx", None)


if __name__ == "__main__":
    skip_networkx()
    sys.exit(main())
