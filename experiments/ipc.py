#! /usr/bin/env python
"""The full grid: suite x budget k x attack method x agent, under time and memory limits.

    .venv/bin/python experiments/ipc.py --all
    .venv/bin/python experiments/ipc.py --budgets 0,1,2,3,4 --time-limit 60 --tasks-per-domain 8 --all
    ADV_EXP_ENVIRONMENT=slurm ADV_SLURM_PARTITION=... .venv/bin/python experiments/ipc.py --all

Defaults: the paper's 7 domains (opt-track instances, airport), k = 0..10, methods window, random-plan and
bruteforce (those the installed adversary offers), the paper's agent (ffcea), 300 s, 3584 MiB.
Data and reports: experiments/data/<name> and experiments/data/<name>-eval/ (name: --name, default ipc).
ADV_EXP_MERGE=DIR[,DIR]: merge other grids' evaluation dirs (say, a later run of another method) before the
reports; runs with the same id (the k=0 runs) are taken from the merged dir.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import grid_options  # noqa: E402
import grid_settings  # noqa: E402
from grid_experiment import AdversaryExperiment, build_tasks  # noqa: E402


def main() -> None:
    grid_options.parse_options("ipc")
    settings = grid_settings.Settings.from_env()
    merge = [d for d in os.environ.get("ADV_EXP_MERGE", "").split(",") if d]  # other grids' eval dirs
    grid_options.run_experiment(AdversaryExperiment(settings, path=grid_options.experiment_path()),
                                build_tasks(settings), merge_from=merge)


if __name__ == "__main__":
    main()
