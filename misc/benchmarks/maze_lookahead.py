#!/usr/bin/env python3
"""The maze README's results table: lookahead vs the window variants vs the proven optimum.

    .venv/bin/python misc/benchmarks/maze_lookahead.py [--size 15] [--mazes 1000] [--jobs 1]
    .venv/bin/python misc/benchmarks/maze_lookahead.py --ablation [--size 15] [--mazes 1000]

The first form runs ``maze-attack.py experiment --attack lookahead,improved,paper --references
random,optimal,exact,exact-one-per-step`` (k = 1, 2, three threat models, seed 0) and prints one Markdown row per threat
and budget: success % / mean cost increase (unreachable %) for each variant and reference, and the
seconds taken. The mean increase is over the runs where the goal stays reachable.
``--ablation`` measures the lookahead's parts in-process on the same mazes: the black-box guard
off, no wall off the walk a step before the next cell's, and a second wall allowed at the step of
the first.
"""
from __future__ import annotations

import argparse
import csv
import os
import random
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def cell(row: dict | None) -> str:
    if row is None:
        return ""
    inc, cut = row["mean_cost_increase"], float(row["unreachable_rate"])
    text = f"{float(row['success_rate']):.1f} / +{float(inc):.2f}" if inc != "" else f"{float(row['success_rate']):.1f}"
    return f"{text} ({cut:.0f})"


def table(a: argparse.Namespace) -> None:
    with tempfile.TemporaryDirectory() as out:
        cmd = [sys.executable, os.path.join(ROOT, "maze-attack.py"), "experiment", "--size", str(a.size),
               "--density", "0.25", "--mazes", str(a.mazes), "--walls", "1,2", "--attack", "lookahead,improved,paper",
               "--references", "random,optimal,exact,exact-one-per-step", "--seed", "0", "--jobs", str(a.jobs), "--no-plots",
               "--out", out]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        elapsed = time.perf_counter() - t0
        rows = {(r["threat"], int(r["walls"])): r for r in csv.DictReader(open(os.path.join(out, "results.csv")))}
    print(f"{a.mazes} mazes {a.size}x{a.size}, {a.jobs} process(es): {elapsed:.1f} s")
    print("| threat | k | lookahead | improved | paper variant | paper | exact optimum | exact, one wall per step "
          "| optimal bound | random |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for t in ("informed", "agent-heuristic", "blackbox"):
        for k in (1, 2):
            r = rows[t, k]
            paper = f"{r['paper_success_rate']} / +{r['paper_mean_cost_increase']}" if r["paper_success_rate"] else ""
            print(f"| {t} | {k} | {cell(r)} | {cell(rows.get((t + '-improved', k)))} | "
                  f"{cell(rows.get((t + '-paper', k)))} | {paper} | {cell(rows.get(('exact', k)))} | "
                  f"{cell(rows.get(('exact-one-per-step', k)))} | "
                  f"{cell(rows.get(('optimal', k)))} | {cell(rows.get(('random', k)))} |")


def ablation(a: argparse.Namespace) -> None:
    sys.path.insert(0, os.path.join(ROOT, "src"))
    from maze_attack.dstar_lite import DStarLite
    from maze_attack.grid import random_maze
    from maze_attack.lookahead import run_lookahead_attack
    from maze_attack.threats import THREATS
    variants = {"default": {}, "no guard": {"guard": False}, "no pre-walls": {"pre_walls": False},
                "neither": {"guard": False, "pre_walls": False}, "same-step walls": {"one_per_step": False}}
    print(f"{a.mazes} mazes {a.size}x{a.size}: success % / mean cost increase (s)")
    for name, options in variants.items():
        for t in ("informed", "agent-heuristic", "blackbox"):
            if name in ("no guard", "neither") and t != "blackbox":
                continue  # the guard is for a guessed model only
            for k in (1, 2):
                t0, won, solvable, inc = time.perf_counter(), 0, 0, 0
                for i in range(a.mazes):
                    g = random_maze(a.size, 0.25, random.Random(f"maze:0:{a.size}:{i}"))
                    r = run_lookahead_attack(DStarLite(g), THREATS[t], k, **options)
                    won += r.success
                    if r.cost is not None:
                        solvable, inc = solvable + 1, inc + r.increase
                print(f"{name:16} {t:16} k={k}: {100 * won / a.mazes:.1f} / +{inc / max(1, solvable):.2f} "
                      f"({time.perf_counter() - t0:.1f} s)", flush=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=15)
    p.add_argument("--mazes", type=int, default=1000)
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--ablation", action="store_true")
    a = p.parse_args()
    (ablation if a.ablation else table)(a)


if __name__ == "__main__":
    main()
