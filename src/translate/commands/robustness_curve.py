"""`./robustness-curve.py`: how fragile is a task? Optimal cost after the best k removals, k = 0..K.

Also the fewest removals that make the task unsolvable, and which operators those are: what a
planner or domain developer asks first about a model. Translates once; one plan pool serves
every budget.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
from pathlib import Path

from ..errors import AdversaryError, ArgumentParser, option_type, OutputError, exit_on
from ..adversary.core.spec import non_negative_int, positive_float
from ..files import write_atomically
from ..adversary.oracle import planner_config
from ..adversary.core.budget import Budget
from ..adversary.relaxed.interdiction import InterdictionSolver
from ..adversary.oracle.fd_search import Oracle
from ..adversary.relaxed.reachability import require_supported
from ..translation import translate

PROG = "robustness-curve"


def curve(task, max_k: int, planner: planner_config.PlannerConfig, time_limit: float | None) -> dict:
    oracle = Oracle(task, planner, Budget(time_limit), jobs=1)
    try:
        solver = InterdictionSolver(oracle)
        rows = []
        for k in range(max_k + 1):
            outcome = solver.best_removal(k)
            rows.append({"k": k, "optimal_cost": outcome.cost, "unsolvable": outcome.unsolvable,
                         "proved": outcome.proved, "open_because": None if outcome.proved else outcome.failure,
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
        if row["unsolvable"]:
            cost, increase = "unsolvable", "inf"
        elif row["optimal_cost"] is None:  # no answer within the limits: say so, claim nothing
            cost, increase = "unknown", "?"
        else:
            cost = f"{row['optimal_cost']:g}"
            increase = "?" if result["base_cost"] is None else f"{row['optimal_cost'] - result['base_cost']:+g}"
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
    write_atomically(path, buffer.getvalue())


def main(argv: list[str] | None = None) -> None:
    parser = ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("domain")
    parser.add_argument("problem")
    parser.add_argument("--max-k", type=option_type(non_negative_int), default=3)
    parser.add_argument("--planner", default=planner_config.DEFAULT_PLANNER, help="an optimal FD search")
    parser.add_argument("--time-limit", type=option_type(positive_float), default=None, help="seconds in all")
    parser.add_argument("--out", type=Path, default=None,
                        help="directory for curve.json/.csv/.md/.png (created if missing)")
    args = parser.parse_args(argv)
    try:
        run(args)
    except AdversaryError as error:
        exit_on(error, PROG)


def run(args: argparse.Namespace) -> None:
    """Translate once, answer every budget, print the table and write the files; raises AdversaryError."""
    planner = planner_config.optimal_planner(args.planner)
    task = translate(args.domain, args.problem)
    require_supported(task, PROG)
    if args.out:
        try:
            args.out.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise OutputError(f"cannot create output directory {args.out}: {error.strerror or error}") from None
    result = curve(task, args.max_k, planner, args.time_limit)
    result.update(domain=args.domain, problem=args.problem, max_k=args.max_k)
    text = markdown(result)
    print(text, end="")
    if args.out:
        try:
            write_outputs(result, text, args.out, f"{Path(args.problem).name}: robustness")
        except OSError as error:
            raise OutputError(f"cannot write to {args.out}: {error.strerror or error}") from None
        print(f"wrote {args.out}/curve.{{json,csv,md,png}}")


def write_outputs(result: dict, text: str, out: Path, title: str) -> None:
    write_atomically(out / "curve.json", json.dumps(result, indent=2) + "\n")
    stream = io.StringIO()
    writer = csv.writer(stream)
    writer.writerow(["k", "optimal_cost", "unsolvable", "proved", "removed"])
    for row in result["rows"]:
        writer.writerow([row["k"], "" if row["optimal_cost"] is None else row["optimal_cost"],
                         row["unsolvable"], row["proved"], " ".join(row["removed"])])
    write_atomically(out / "curve.csv", stream.getvalue())
    write_atomically(out / "curve.md", text)
    plot(result, out / "curve.png", title)
