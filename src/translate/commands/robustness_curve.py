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
import time
from pathlib import Path

from ..gc_tuning import collect_less_often
from ..errors import AdversaryError, ArgumentParser, option_type, OutputError, UsageError, exit_on
from ..adversary.core.spec import non_negative_int, positive_float, text_value
from ..files import write_atomically
from ..adversary.oracle import planner_config
from ..adversary.core.budget import Budget
from ..adversary import threat_model
from ..adversary.core.removal import RemovalModel
from ..adversary.core.spec import AdversarySpec
from ..adversary.relaxed.frontier import frontier
from ..adversary.relaxed.interdiction import InterdictionSolver
from ..adversary.threat_model import THREAT_KEYS
from ..adversary.oracle.fd_search import SKIPPED, TIMEOUT, Oracle
from ..adversary.relaxed.reachability import require_supported
from ..translation import translate

PROG = "robustness-curve"


def curve(task, model: RemovalModel, planner: planner_config.PlannerConfig, budget: Budget) -> dict:
    """The frontier up to the model's budget; the fewest removals to unsolvability come with it."""
    oracle = Oracle(task, planner, budget)
    try:
        solver = InterdictionSolver(oracle, model=model)
        found = frontier(solver, model.budget)
    finally:
        oracle.close()
    open_because = found.open_because
    if open_because == SKIPPED and budget.expired():  # the next question was not asked: no time was left
        open_because = TIMEOUT
    last = found.rows[-1] if found.rows else None
    vital = last if last is not None and last["unsolvable"] else None
    return {"base_cost": solver.base.cost, "rows": found.rows, "frontier": found.points,
            "frontier_complete": found.complete, "frontier_open_because": open_because,
            "min_removals_to_unsolvable": vital["budget_used"] if vital else None,
            "min_removals_proved": found.complete,
            "vital_operators": (vital["removed"] if model.is_plain else vital["units"]) if vital else [],
            "planner_calls": solver.calls, "plans_collected": len(solver.pool), "planner": oracle.planner.name,
            **({} if model.is_plain else {"units": model.kind, "keep": "solvable" if model.keep_solvable else "any",
                                          "surface_units": len(model.units)})}


def points_text(points: list[dict]) -> str:
    """Pareto points as `(budget, optimal cost)` pairs, `unsolvable` where no plan is left."""
    return " ".join(f"({p['budget']}, {'unsolvable' if p['optimum'] is None else format(p['optimum'], 'g')})"
                    for p in points)


# what an unfinished frontier ran into, by the oracle's status; others are printed as they are
_REASONS = {"timeout": "time ran out", "out-of-memory": "memory ran out", "gave-up": "the planner gave up"}


def open_reason(result: dict) -> str:
    """Why the frontier (and so the fewest removals) is not proved, in words."""
    status = result.get("frontier_open_because")
    return _REASONS.get(status, status or "time ran out")


def markdown(result: dict) -> str:
    by_units = "units" in result  # a surface, units or a Stackelberg task: name the units, not operators
    lines = [f"| {'budget' if by_units else 'k'} | optimal cost | increase | removed {'units' if by_units else 'operators'} "
             f"| proved |", "|---|---|---|---|---|"]
    for row in result["rows"]:
        if row["unsolvable"]:
            cost, increase = "unsolvable", "inf"
        elif row["optimal_cost"] is None:  # no answer within the limits: say so, claim nothing
            cost, increase = "unknown", "?"
        else:
            cost = f"{row['optimal_cost']:g}"
            increase = "?" if result["base_cost"] is None else f"{row['optimal_cost'] - result['base_cost']:+g}"
        removed = row["units"] if by_units else row["removed"]
        lines.append(f"| {row['k']} | {cost} | {increase} | {' '.join(removed) or '-'} | {row['proved']} |")
    fewest = result["min_removals_to_unsolvable"]
    lines.append("")
    lines.append(f"Fewest removals to unsolvability: {fewest if fewest is not None else 'more than K'}"
                 + (f" ({' '.join(result['vital_operators'])})" if fewest else "")
                 + ("" if result["min_removals_proved"] else f" (not proved: {open_reason(result)})"))
    lines.append(f"Pareto frontier (budget, optimal cost): {points_text(result['frontier'])}"
                 + ("" if result["frontier_complete"] else f" (incomplete: {open_reason(result)})"))
    return "\n".join(lines) + "\n"


def plot(result: dict, path: Path, title: str) -> None:
    # Figure and the Agg canvas directly: importing pyplot costs a third of a second more, per run
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rows = result["rows"]
    finite = [r["optimal_cost"] for r in rows if not r["unsolvable"] and r["optimal_cost"] is not None]
    top = (max(finite) if finite else 1) * 1.15 + 1
    figure = Figure(figsize=(5, 3.2))
    FigureCanvasAgg(figure)
    axis = figure.subplots()
    ks = [r["k"] for r in rows]
    # an unanswered budget (time ran out) gets no bar, only a "?"
    heights = [top if r["unsolvable"] else r["optimal_cost"] or 0 for r in rows]
    colors = ["#b03a2e" if r["unsolvable"] else "#2e86c1" for r in rows]
    axis.bar(ks, heights, color=colors)
    for r, h in zip(rows, heights):
        label = "unsolvable" if r["unsolvable"] else "?" if r["optimal_cost"] is None else f"{r['optimal_cost']:g}"
        axis.text(r["k"], h, label, ha="center", va="bottom", fontsize=8)
    axis.set_xlabel("operators removed (k)")
    axis.set_ylabel("optimal plan cost")
    axis.set_title(title, fontsize=9)
    axis.set_xticks(ks)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=120)
    write_atomically(path, buffer.getvalue())


def main(argv: list[str] | None = None) -> None:
    parser = ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("domain")
    parser.add_argument("problem")
    parser.add_argument("--max-k", type=option_type(non_negative_int), default=None,
                        help="largest budget (default 3; with units or a Stackelberg task: to the end)")
    for key in THREAT_KEYS:
        parser.add_argument(f"--{key.name}", type=option_type(key.parse), default=key.default, help=key.help)
    parser.add_argument("--planner", type=option_type(text_value), default=planner_config.AUTO,
                        help="an optimal FD search")
    parser.add_argument("--time-limit", type=option_type(positive_float), default=None, help="seconds in all")
    parser.add_argument("--out", type=Path, default=None,
                        help="directory for curve.json/.csv/.md and frontier.json (created if missing)")
    parser.add_argument("--plot", action="store_true",
                        help="also draw curve.png in --out (matplotlib: about 1.3 s of CPU, more than a small "
                             "task's whole frontier)")
    args = parser.parse_args(argv)
    collect_less_often()
    try:
        run(args)
    except AdversaryError as error:
        exit_on(error, PROG)


def run(args: argparse.Namespace) -> None:
    """Translate once, answer every budget, print the table and write the files; raises AdversaryError."""
    started = time.monotonic()
    # --time-limit counts from here, translation included, as FD's --overall-time-limit does: on Stackelberg
    # nomystery prob14 translating takes about 12 s, and a 30 s limit had run 42 s
    budget = Budget(args.time_limit)
    if args.plot and not args.out:
        raise UsageError("--plot needs --out DIR (where curve.png goes)")
    planner = planner_config.optimal_planner(args.planner)
    task = translate(args.domain, args.problem)
    options = {key.name: getattr(args, key.name.replace("-", "_")) for key in THREAT_KEYS}
    spec = AdversarySpec("", "exact", args.max_k if args.max_k is not None else 0, 0, args.time_limit, options)
    model = threat_model.build(task, spec, (args.domain, args.problem))
    model.budget = args.max_k if args.max_k is not None else (3 if model.is_plain else sum(model.costs))
    require_supported(task, PROG)
    if args.out:
        try:
            args.out.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise OutputError(f"cannot create output directory {args.out}: {error.strerror or error}") from None
    result = curve(task, model, planner, budget)
    # wall clock from the start, translation included
    result.update(domain=args.domain, problem=args.problem, max_k=model.budget,
                  seconds=round(time.monotonic() - started, 3))
    text = markdown(result)
    print(text, end="")
    if args.out:
        try:
            write_outputs(result, text, args.out, f"{Path(args.problem).name}: robustness" if args.plot else None)
        except OSError as error:
            raise OutputError(f"cannot write to {args.out}: {error.strerror or error}") from None
        print(f"wrote {args.out}/curve.{{json,csv,md{',png' if args.plot else ''}}} and frontier.json")


def write_outputs(result: dict, text: str, out: Path, title: str | None) -> None:
    """curve.json, frontier.json, curve.csv, curve.md and, with a title, the plot curve.png."""
    write_atomically(out / "curve.json", json.dumps(result, indent=2) + "\n")
    write_atomically(out / "frontier.json", json.dumps({"frontier": result["frontier"],
                                                        "complete": result["frontier_complete"],
                                                        "open_because": result["frontier_open_because"]},
                                                       indent=2) + "\n")
    stream = io.StringIO()
    writer = csv.writer(stream)
    writer.writerow(["k", "optimal_cost", "unsolvable", "proved", "removed"])
    for row in result["rows"]:
        writer.writerow([row["k"], "" if row["optimal_cost"] is None else row["optimal_cost"],
                         row["unsolvable"], row["proved"], " ".join(row["removed"])])
    write_atomically(out / "curve.csv", stream.getvalue())
    write_atomically(out / "curve.md", text)
    if title is not None:
        plot(result, out / "curve.png", title)
