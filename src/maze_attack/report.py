"""Writing experiment results: CSV (the contract), Markdown, and the figures."""
from __future__ import annotations

import csv
import io
from pathlib import Path

from adversarial_translate.files import write_atomically

from .dstar_lite import DStarLite
from .experiment import COLUMNS, Config, Outcome, attack_with, load_tables, maze_for
from .plots import draw_maze, success_chart


def to_csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(COLUMNS), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


def to_markdown(rows: list[dict]) -> str:
    head = ("threat", "walls", "size", "mazes", "success_rate", "paper_success_rate", "mean_cost_increase",
            "paper_mean_cost_increase", "mean_cost_increase_successful", "unreachable_rate",
            "prediction_accuracy")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(str(r[c]) for c in head) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def write_outputs(outcomes: list[Outcome], out: Path, plots: bool = True) -> list[Path]:
    """results.csv / results.md for all sizes, one chart per size, one attacked maze."""
    out.mkdir(parents=True, exist_ok=True)
    rows = [r for o in outcomes for r in o.rows()]
    written = [out / "results.csv", out / "results.md"]
    write_atomically(out / "results.csv", to_csv(rows))
    write_atomically(out / "results.md", to_markdown(rows))
    if not plots:
        return written
    for o in outcomes:
        threats = [m for m, _ in o.cfg.methods()]
        png = out / f"success_rates_{o.cfg.size}x{o.cfg.size}.png"
        success_chart(o.rows(), threats, str(png),
                      f"{o.cfg.mazes} mazes {o.cfg.size}x{o.cfg.size}, wall density {o.cfg.density}")
        written.append(png)
    first = outcomes[0]
    if first.showcase[0] >= 0:
        png = out / "attacked_maze.png"
        draw_showcase(first.cfg, first.showcase[0], str(png))
        written.append(png)
    return written


def draw_showcase(cfg: Config, index: int, path: str, method: str | None = None, k: int | None = None) -> None:
    """Re-run one maze of the experiment and draw the agent's path before and after the attack."""
    name = method or cfg.methods()[0][0]
    k = max(cfg.walls) if k is None else k
    grid = maze_for(cfg, index)
    agent = DStarLite(grid, cfg.heuristic)
    result = attack_with(cfg, load_tables(cfg), name, agent, k)
    inc = "goal unreachable" if result.cost is None else f"+{result.increase} steps"
    draw_maze(grid, agent.planned_path() or [], result.path, result.walls, path,
              f"{name} attack, k={k}, maze #{index} (seed {cfg.seed}): {inc}")
