#! /usr/bin/env python
"""CI smoke experiment: 2 tiny IPC tasks x k in {0, 1} x one method, through lab to the reports.

    .venv/bin/python experiments/smoke.py --all        # or step names: build start parse fetch derive ...

Tasks: airport p01 and p02 under DOWNWARD_BENCHMARKS (else two bundled air-cargo tasks, which
unified-planning cannot validate: their validation status is "error"). Data: experiments/data/smoke*.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from downward.suites import Task  # noqa: E402

import grid_options  # noqa: E402
import grid_settings  # noqa: E402
from adversarial_translate.benchmarks import benchmarks_root as find_benchmarks  # noqa: E402
from grid_experiment import AdversaryExperiment, build_tasks  # noqa: E402

SMOKE_TASKS = ["airport:p01-airport1-p1.pddl", "airport:p02-airport1-p1.pddl"]
SMOKE_DEFAULTS = {"suite": SMOKE_TASKS, "budgets": [0, 1], "methods": ["random-plan"], "agents": ["ffcea"],
                  "time_limit": 60, "memory_limit": 2048, "processes": 2}


def smoke_tasks(settings: grid_settings.Settings) -> list[Task]:
    """The IPC smoke tasks if the benchmarks are there, else two bundled air-cargo tasks."""
    if find_benchmarks() is not None:
        return build_tasks(settings)  # a suite entry that does not exist there is an error, said so
    cargo = grid_settings.EXAMPLES / "air-cargo"
    return [Task("air-cargo", p, problem_file=cargo / p, domain_file=cargo / "domain.pddl")
            for p in ("p02.pddl", "p03-one-plane.pddl")]


def main() -> None:
    grid_options.parse_options("smoke")
    settings = grid_settings.Settings.from_env(**SMOKE_DEFAULTS)
    grid_options.run_experiment(AdversaryExperiment(settings, path=grid_options.experiment_path()),
                                smoke_tasks(settings))


if __name__ == "__main__":
    main()
