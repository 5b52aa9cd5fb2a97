#! /usr/bin/env python
"""Robustness suites through lab: ``make-robustness-suite.py`` once per task, locally or on Slurm.

    .venv/bin/python experiments/robustness_suite.py --suite gripper,blocks --budgets 1,2,3 --out /shared/suites --all
    ADV_EXP_ENVIRONMENT=slurm ADV_SLURM_PARTITION=... .venv/bin/python experiments/robustness_suite.py \\
        --suite airport --spec keep=solvable --out /shared/suites --all

For large suites: each lab run attacks one task at every budget (``--only PROBLEM``) and writes into the
shared ``--out`` directory (it must be reachable from every node); the ``manifests`` step then merges the
tasks' results into each ``<suite>-k<K>/manifest.json``. ``--time-limit`` is per attack, ``--memory-limit``
per task. A rerun of the experiment skips finished tasks, as the command does.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from lab.experiment import Experiment  # noqa: E402

import grid_options  # noqa: E402
import grid_settings  # noqa: E402
import parsers  # noqa: E402
from adversarial_translate.errors import AdversaryError, UsageError, exit_on  # noqa: E402
from adversarial_translate.export.suite_writer import attacked_folder, write_manifest  # noqa: E402
from grid_experiment import add_run_steps, build_tasks, task_run  # noqa: E402
from slurm_env import make_environment  # noqa: E402

SCRIPT = grid_settings.REPO / "make-robustness-suite.py"
DEFAULTS = {"budgets": [1, 2, 3], "time_limit": 300, "memory_limit": 3584}
OPTIONS = {"--suite", "--budgets", "--time-limit", "--memory-limit", "--processes", "--environment", "--name",
           "--spec", "--out"}
HELP = {"--time-limit": "seconds per attack", "--memory-limit": "MiB per task (its attacks and planner calls)"}
SLACK_S = 60  # translation and writing, beyond the attacks' own limits


class SuiteExperiment(Experiment):
    """One run per task: the task attacked at every budget, its PDDL and results written under --out."""

    def __init__(self, settings: grid_settings.Settings, out: Path, keys: str, path: str | None = None) -> None:
        super().__init__(path=path, environment=make_environment(settings.environment, settings.processes,
                                                                 settings.memory_limit))
        self.settings, self.out, self.keys = settings, out, keys
        self.folders: set[Path] = set()
        for parser in parsers.suite_parsers():
            self.add_parser(parser)
        self.set_property("settings", settings.as_property())

    def add_task_runs(self, tasks: list) -> None:
        s = self.settings
        budgets = ",".join(map(str, s.budgets))
        for task in tasks:
            folder = Path(task.problem_file).parent
            self.folders.add(folder)
            run = task_run(self, task, "robustness-suite", s, budgets=budgets, spec=self.keys)
            command = [sys.executable, str(SCRIPT), str(folder), "--only", task.problem, "--k", budgets,
                       "--out", str(self.out), "--time-limit", str(s.time_limit), *(["--spec", self.keys] * bool(self.keys))]
            limit = (s.time_limit + SLACK_S) * len(s.budgets)
            run.add_command("suite", command, time_limit=limit, wall_time_limit=limit, memory_limit=s.memory_limit)
            self.add_run(run)

    def merge_manifests(self) -> None:
        for folder in sorted(self.folders):
            for k in self.settings.budgets:
                target = attacked_folder(self.out, folder, k)
                if target.is_dir():
                    manifest = write_manifest(target, folder, k, self.keys)
                    print(f"{target}/manifest.json: {manifest['done']} done, {manifest['errors']} errors")

    def add_standard_steps(self) -> None:
        add_run_steps(self)
        self.add_step("manifests", self.merge_manifests)


def main() -> None:
    grid_options.parse_options("robustness-suite", only=OPTIONS, help_of=HELP)
    settings = grid_settings.Settings.from_env(**DEFAULTS)
    keys, out = os.environ.get("ADV_EXP_SPEC", ""), os.environ.get("ADV_EXP_OUT")
    if not out:
        exit_on(UsageError("--out DIR is required (a directory every run can write to)"), "experiments")
    try:
        from adversarial_translate.commands.make_robustness_suite import check_keys
        check_keys(keys)
    except AdversaryError as error:
        exit_on(error, "experiments")
    if 0 in settings.budgets:
        exit_on(UsageError("--budgets: the suites are attacked copies, k >= 1"), "experiments")
    grid_options.run_experiment(SuiteExperiment(settings, Path(out).resolve(), keys, path=grid_options.experiment_path()),
                                build_tasks(settings))


if __name__ == "__main__":
    main()
