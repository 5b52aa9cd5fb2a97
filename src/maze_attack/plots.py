"""Figures: success rates in the style of the paper's Figure 6, and one attacked maze."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from .grid import Grid  # noqa: E402


def success_chart(rows: list[dict], threats: list[str], path: str, title: str = "") -> None:
    """One panel per threat model; bars for 1 and 2 walls: ours, paper, optimal bound, random."""
    budgets = sorted({r["walls"] for r in rows})
    by = {(r["threat"], r["walls"]): r for r in rows}
    fig, axes = plt.subplots(1, len(threats), figsize=(4.2 * len(threats), 3.8), sharey=True, squeeze=False)
    series = [("ours", None, "#1f77b4", ""), ("paper", "paper_success_rate", "#aec7e8", "//"),
              ("optimal", "optimal", "#2ca02c", ""), ("random", "random", "#7f7f7f", "")]
    width = 0.8 / len(series)
    for ax, threat in zip(axes[0], threats):
        for j, (label, key, color, hatch) in enumerate(series):
            xs, ys = [], []
            for i, k in enumerate(budgets):
                if key is None:
                    row = by.get((threat, k))
                elif key == "paper_success_rate":
                    row = by.get((threat, k))
                    row = {"success_rate": row[key]} if row and row[key] != "" else None
                else:
                    row = by.get((key, k))
                if row is not None:
                    xs.append(i + (j - (len(series) - 1) / 2) * width)
                    ys.append(float(row["success_rate"]))
            bars = ax.bar(xs, ys, width, label=label, color=color, hatch=hatch, edgecolor="black", linewidth=0.5)
            ax.bar_label(bars, fmt="%.0f", fontsize=7)
        ax.set_xticks(range(len(budgets)), [f"{k} wall{'s' if k != 1 else ''}" for k in budgets])
        ax.set_title(threat)
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
    axes[0][0].set_ylabel("success rate (%)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(series), fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)


def draw_maze(grid: Grid, before: list[int], after: list[int], placed: list[int], path: str,
              title: str = "") -> None:
    """Walls black, adversarial walls red, planned path (before) dashed, travelled path (after) solid."""
    w, h = grid.width, grid.height
    image = [[1 if grid.walls[y * w + x] else 0 for x in range(w)] for y in range(h)]
    for c in placed:
        image[c // w][c % w] = 2
    fig, ax = plt.subplots(figsize=(max(4, w * 0.32), max(4, h * 0.32) + 0.4))
    ax.imshow(image, cmap=ListedColormap(["white", "black", "red"]), vmin=0, vmax=2)
    for cells, style, color, label in ((before, "--", "tab:blue", f"before ({len(before) - 1} steps)"),
                                       (after, "-", "tab:orange", f"after ({len(after) - 1} steps)")):
        if cells:
            ax.plot([c % w for c in cells], [c // w for c in cells], style, color=color, lw=2, label=label)
    for c, marker, label in ((grid.start, "o", "start"), (grid.goal, "*", "goal")):
        ax.plot(c % w, c // w, marker, color="green", ms=11, mec="black", label=label)
    ax.plot([], [], "s", color="red", label=f"adversarial walls ({len(placed)})")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.01), ncol=3)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
