"""`./robustness-curve.py`: how fragile is a task? Optimal cost after the best k removals, k = 0..K.

Also the fewest removals that make the task unsolvable, and which operators those are: what a
planner or domain developer asks first about a model. Translates once; one plan pool serves
every budget.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import math
import sys
from pathlib import Path

from ..adversary.oracle import planner_config
from ..adversary.core.budget import Budget
from ..adversary.relaxed.interdiction import InterdictionSolver
from ..adversary.oracle.fd_search import Oracle
from ..adversary.relaxed.reachability import unsupported_features
from ..adversary.core.report import write_atomically
from ..translator import translate

SEARCH_UNSUPPORTED, DRIVER_INPUT_ERROR = 34, 36


def curve(task, max_k: int, planner: str, time_limit: float | None) -> dict:
    oracle = Oracle(task, planner_config.from_text(planner), Budget(time_limit), jobs=1)
    try:
        solver = InterdictionSolver(oracle)
        rows = []
        for k in range(max_k + 1):
            outcome = solver.best_removal(k)
            rows.append({"k": k, "optimal_cost": outcome.cost, "unsolvable": outcome.unsolvable,
                         "proved": outcome.proved,
                         "removed": sorted(task.operators[i].name for i in outcome.removed)})
            if outcome.unsolvable and outcome.proved:
                break
        vital = solver.fewest_to_unsolvable(max_k)
    finally:
        oracle.close()
    return {"base_cost": solver.base.cost, "rows": rows,
            "min_removals_to_unsolvable": len(vital.removed) if vital.unsolvable else None,
            "min_removals_proved": vital.proved,
            "vital_operators": sorted(task.operators[i].name for i in vital.removed),
            "planner_calls": solver.calls, "plans_collected": len(solver.pool)}


def markdown(result: dict) -> str:
    lines = ["| k | optimal cost | increase | removed operators | proved |", "|---|---|---|---|---|"]
    for row in result["rows"]:
        cost = "unsolvable" if row["unsolvable"] else f"{row['optimal_cost']:g}"
        increase = "inf" if row["unsolvable"] else f"{row['optimal_cost'] - result['base_cost']:+g}"
        lines.append(f"| {row['k']} | {cost} | {increase} | {' '.join(row['removed']) or '-'} | {row['proved']} |")
    fewest = result["min_removals_to_unsolvable"]
    lines.append("")
    lines.append(f"Fewest removals to unsolvability: {fewest if fewest is not None else 'more than K'}"
                 + (f" ({' '.join(result['vital_operators'])})" if fewest else "")
                 + ("" if result["min_removals_proved"] else " (not proved: time ran out)"))
    return "\n".join(lines) + "\n"


def plot(result: dict, path: Path, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result["rows"]
    finite = [r["optimal_cost"] for r in rows if not r["unsolvable"]]
    top = (max(finite) if finite else 1) * 1.15 + 1
    figure, axis = plt.subplots(figsize=(5, 3.2))
    ks = [r["k"] for r in rows]
    heights = [top if r["unsolvable"] else r["optimal_cost"] for r in rows]
    colors = ["#b03a2e" if r["unsolvable"] else "#2e86c1" for r in rows]
    axis.bar(ks, heights, color=colors)
    for r, h in zip(rows, heights):
        axis.text(r["k"], h, "unsolvable" if r["unsolvable"] else f"{r['optimal_cost']:g}",
                  ha="center", va="bottom", fontsize=8)
    axis.set_xlabel("operators removed (k)")
    axis.set_ylabel("optimal plan cost")
    axis.set_title(title, fontsize=9)
    axis.set_xticks(ks)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=120)
    plt.close(figure)
    temporary = path.with_name(f".{path.name}.tmp")
    temporary.write_bytes(buffer.getvalue())
    temporary.replace(path)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("domain")
    parser.add_argument("problem")
    parser.add_argument("--max-k", type=int, default=3)
    parser.add_argument("--planner", default="astar(lmcut())", help="an optimal FD search")
    parser.add_argument("--time-limit", type=float, default=None, help="seconds in all")
    parser.add_argument("--out", type=Path, default=None, help="directory for curve.json/.csv/.png")
    args = parser.parse_args(argv)
    if args.max_k < 0:
        print("robustness-curve: --max-k must be >= 0", file=sys.stderr)
        sys.exit(DRIVER_INPUT_ERROR)
    if args.out and not args.out.is_dir():
        print(f"robustness-curve: output directory {args.out} does not exist", file=sys.stderr)
        sys.exit(DRIVER_INPUT_ERROR)
    from fast_downward.translate import options
    options.set_options([args.domain, args.problem])
    with contextlib.redirect_stdout(io.StringIO()):
        task = translate(args.domain, args.problem)
    features = unsupported_features(task)
    if features:
        print(f"robustness-curve: tasks with {' and '.join(features)} are not supported", file=sys.stderr)
        sys.exit(SEARCH_UNSUPPORTED)
    result = curve(task, args.max_k, args.planner, args.time_limit)
    result.update(domain=args.domain, problem=args.problem, max_k=args.max_k)
    text = markdown(result)
    print(text, end="")
    if args.out:
        write_atomically(args.out / "curve.json", json.dumps(result, indent=2) + "\n")
        stream = io.StringIO()
        writer = csv.writer(stream)
        writer.writerow(["k", "optimal_cost", "unsolvable", "proved", "removed"])
        for row in result["rows"]:
            writer.writerow([row["k"], "" if row["optimal_cost"] is None else row["optimal_cost"],
                             row["unsolvable"], row["proved"], " ".join(row["removed"])])
        write_atomically(args.out / "curve.csv", stream.getvalue())
        write_atomically(args.out / "curve.md", text)
        plot(result, args.out / "curve.png", f"{Path(args.problem).name}: robustness")
        print(f"wrote {args.out}/curve.{{json,csv,md,png}}")
