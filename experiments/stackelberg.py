#! /usr/bin/env python
"""The Pareto frontier (``robustness-curve.py``) over a Stackelberg suite, with a coverage report.

    .venv/bin/python experiments/stackelberg.py --all
    .venv/bin/python experiments/stackelberg.py --suite nomystery-tc1,transport-tc1:prob01 --time-limit 60 --all
    ADV_EXP_ENVIRONMENT=slurm ADV_SLURM_PARTITION=... .venv/bin/python experiments/stackelberg.py --all

Suite entries are FAMILY[:PROBLEM]: a folder under the benchmarks root or its ``stackelberg-aaai18/``, or a
short name (``nomystery-tc1`` .. ``transport-tc4``); default: the shared families. One run per task and threat
model (``--threats``; the curve takes the keys as ``--surface`` etc.). Each run calls the curve as the command
``curve`` with ``--time-limit`` (its own budget) under lab's memory limit and, above both, lab's time limits.
A task is covered when its frontier is complete within the time limit. Reports: ``absolute`` (lab's table)
and ``coverage`` (``coverage.md`` and ``coverage.json``). Data: experiments/data/<name>[-eval]/ (name:
--name, default stackelberg).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from downward.reports.absolute import AbsoluteReport  # noqa: E402
from downward.suites import Task  # noqa: E402
from lab.experiment import Experiment, Run  # noqa: E402

import grid_options  # noqa: E402
import grid_settings  # noqa: E402
import parsers  # noqa: E402
import reports  # noqa: E402
from adversarial_translate.benchmarks import SHORT_NAMES, suite_tasks  # noqa: E402
from adversarial_translate.errors import UsageError, exit_on  # noqa: E402
from grid_experiment import add_run_steps, task_run  # noqa: E402
from slurm_env import make_environment  # noqa: E402

CURVE = grid_settings.REPO / "robustness-curve.py"
DEFAULTS = {"suite": list(SHORT_NAMES), "time_limit": 300, "memory_limit": 4096}
OPTIONS = {"--suite", "--time-limit", "--memory-limit", "--threats", "--processes", "--environment", "--name"}
HELP = {"--suite": "comma-separated FAMILY[:PROBLEM] (short names such as nomystery-tc1)",
        "--time-limit": "seconds per task (the curve's --time-limit)", "--memory-limit": "MiB per task"}
#: lab's limits stop a curve that overruns its own (its translation is not counted in it) by this much.
SLACK_S = 30
ABSOLUTE_ATTRIBUTES = ["coverage", "frontier_complete", "frontier_size", "frontier_time", "curve_cpu_time",
                       "base_cost", "planner_calls", "error"]


def stackelberg_tasks(settings: grid_settings.Settings, root: Path | None = None) -> list[Task]:
    """lab tasks of the suite's FAMILY[:PROBLEM] entries, the family as the domain."""
    root = root or grid_settings.benchmarks_root()
    try:
        found = suite_tasks(settings.suite, root)
    except ValueError as error:
        exit_on(UsageError(str(error)), "experiments")
    return [Task(name.split(":")[0], problem.name, problem_file=problem, domain_file=domain)
            for name, domain, problem in found]


class FrontierExperiment(Experiment):
    """lab's Experiment running the frontier once per task and threat model."""

    def __init__(self, settings: grid_settings.Settings, path: str | None = None) -> None:
        super().__init__(path=path, environment=make_environment(settings.environment, settings.processes,
                                                                 settings.memory_limit))
        self.settings = settings
        for parser in parsers.frontier_parsers():
            self.add_parser(parser)
        self.set_property("settings", settings.as_property())

    def add_task_runs(self, tasks: list[Task]) -> None:
        for task in tasks:
            for threat in self.settings.threats:
                self.add_run(self._make_run(task, threat))

    def _make_run(self, task: Task, threat: grid_settings.Threat) -> Run:
        s = self.settings
        algorithm = "frontier" if threat.is_none else f"frontier-{threat.label}"
        run = task_run(self, task, algorithm, s, adv_threat=threat.label)
        run.add_command("curve", [sys.executable, str(CURVE), "{domain}", "{problem}", "--time-limit",
                                  str(s.time_limit), *threat.curve_options(), "--out", "."],
                        time_limit=s.time_limit + SLACK_S, wall_time_limit=s.time_limit + SLACK_S,
                        memory_limit=s.memory_limit, soft_stdout_limit=10 * 1024, hard_stdout_limit=50 * 1024)
        return run

    def add_standard_steps(self) -> None:
        """build, start, parse, fetch, and the reports (lab's absolute table, our coverage report)."""
        add_run_steps(self)
        self.add_report(AbsoluteReport(attributes=ABSOLUTE_ATTRIBUTES), name="absolute")
        self.add_report(reports.FrontierCoverage(time_limit=self.settings.time_limit,
                                                 memory_limit=self.settings.memory_limit), name="coverage")


def main() -> None:
    grid_options.parse_options("stackelberg", only=OPTIONS, help_of=HELP)
    settings = grid_settings.Settings.from_env(**DEFAULTS)
    grid_options.run_experiment(FrontierExperiment(settings, path=grid_options.experiment_path()),
                                stackelberg_tasks(settings))


if __name__ == "__main__":
    main()
