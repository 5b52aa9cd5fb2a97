#!/usr/bin/env python3
"""Fuzz the front doors: `misc/fuzz/run.py --cases 10000 --seed 1 --out /tmp/fuzz-10k`.

Cases SEED-0 .. SEED-(N-1) (or --start onwards); `--case ID` reruns single cases and saves their
reproducers whatever the outcome. Writes OUT/summary.{md,json} and OUT/repro/ID for each case with a
violation. Exit status 0 without violations, 1 with some. Run it niced on a shared machine.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))  # misc/, so `fuzz` imports as a package

from fuzz import runner  # noqa: E402
from fuzz.cases import parse_id  # noqa: E402


def _case_id(text: str) -> str:
    try:
        parse_id(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return text


def _count(text: str) -> int:
    if not (text.isascii() and text.isdigit()):
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got {text!r}")
    return int(text)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=_count, default=1000, help="number of cases (1000)")
    parser.add_argument("--seed", type=_count, default=1, help="the run's seed: case ids are SEED-INDEX (1)")
    parser.add_argument("--start", type=_count, default=0, help="first case index (0)")
    parser.add_argument("--case", type=_case_id, action="append", default=[], metavar="ID",
                        help="rerun this case (repeatable); implies saving its reproducer")
    parser.add_argument("--out", type=Path, default=Path("fuzz-out"), help="summaries and reproducers (fuzz-out)")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    args = parser.parse_args(argv)
    if args.case:
        summary = runner.run(args.case, args.out, save_all=True)
        for record in summary.records or []:
            print(json.dumps({k: record[k] for k in ("id", "code", "violations")}))
        print(f"{len(args.case)} cases, {len(summary.records)} with violations; reproducers in {args.out}/repro/")
    else:
        ids = [f"{args.seed}-{i}" for i in range(args.start, args.start + args.cases)]
        summary = runner.run(ids, args.out, seed=args.seed, progress=not args.quiet)
        data = summary.as_json()
        print(json.dumps({k: data[k] for k in ("cases", "seconds", "exit_codes", "violating_cases", "violations",
                                                "unsolvable_claims")}, indent=1))
        print(f"summary: {args.out}/summary.md")
    return 1 if summary.records else 0


if __name__ == "__main__":
    sys.exit(main())
