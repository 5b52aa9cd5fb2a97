#!/usr/bin/env python3
"""Wall time of the contract experiment (1000 mazes x 3 threat models x 2 budgets, 15x15).

    .venv/bin/python misc/benchmarks/maze_experiment_time.py [--mazes 1000] [--jobs 2]

Runs ``maze-attack.py experiment`` in a subprocess (references random and optimal included,
plots included) and prints the elapsed seconds; the budget is 120 s on a 2-core machine.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mazes", type=int, default=1000)
    p.add_argument("--size", type=int, default=15)
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as out:
        cmd = [sys.executable, os.path.join(ROOT, "maze-attack.py"), "experiment", "--size", str(a.size),
               "--density", "0.25", "--mazes", str(a.mazes), "--walls", "1,2", "--threats",
               "informed,agent-heuristic,blackbox", "--seed", "0", "--jobs", str(a.jobs), "--out", out]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        elapsed = time.perf_counter() - t0
    verdict = "within" if elapsed <= 120 else "OVER"
    print(f"experiment {a.mazes} mazes {a.size}x{a.size}, {a.jobs} processes: {elapsed:.1f} s ({verdict} the 120 s budget)")


if __name__ == "__main__":
    main()
