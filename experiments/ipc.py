#! /usr/bin/env python
"""The full grid: suite x budget k x attack method x agent, under time and memory limits.

    .venv/bin/python experiments/ipc.py --all
    .venv/bin/python experiments/ipc.py --budgets 0,1,2,3,4 --time-limit 60 --tasks-per-domain 8 --all
    ADV_EXP_ENVIRONMENT=slurm ADV_SLURM_PARTITION=... .venv/bin/python experiments/ipc.py --all

Defaults: the paper's 7 domains (opt-track instances, airport), k = 0..10, methods window, random-plan and
bruteforce (those the installed adversary offers), the paper's agent (ffcea), 300 s, 3584 MiB.
Data and reports: experiments/data/<name> and experiments/data/<name>-eval/ (name: --name, default ipc).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cli  # noqa: E402
import project  # noqa: E402
from experiment import AdversaryExperiment, build_tasks  # noqa: E402


def main() -> None:
    cli.parse_options("ipc")
    settings = project.Settings.from_env()
    exp = AdversaryExperiment(settings, path=cli.experiment_path())
    exp.add_task_runs(build_tasks(settings))
    exp.add_standard_steps()
    exp.run_steps()


if __name__ == "__main__":
    main()
