#! /usr/bin/env python
"""The online grid: domains x budgets x online threat models, beside offline methods at the same budgets.

    .venv/bin/python experiments/online.py --all
    .venv/bin/python experiments/online.py --suite hiking-opt14-strips,nomystery-tc1 --budgets 0,1,2,3,4 \\
        --online-threats informed,blackbox --methods window --threats "keep=solvable" --all

Runs: the unattacked agent (k=0), then for every k > 0 and threat-model key set (--threats, e.g.
keep=solvable), each online threat (``mode=online,threat=T``, algorithm ``<agent>-online-<T>-k<k>``)
and each offline method (``<agent>-<method>-k<k>``). The executed cost of an online run is its plan
file's and its log's "Plan cost", so FD's parsers, derive (cost increase, success) and the reports
treat online and offline alike: the success-vs-budget figure draws both in one panel per domain.
Defaults: the paper's 7 domains, k = 0..4, the paper's agent (ffcea), 300 s, 3584 MiB, offline
window and bruteforce. Data: experiments/data/online and online-eval/.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from downward import suites  # noqa: E402

import grid_options  # noqa: E402
import grid_settings  # noqa: E402
from adversarial_translate.errors import UsageError, exit_on  # noqa: E402
from grid_experiment import AdversaryExperiment, add_fd_commands, build_tasks, task_run  # noqa: E402

ONLINE_THREATS = ("informed", "agent-heuristic", "blackbox")
ONLINE_DEFAULTS = {"budgets": [0, 1, 2, 3, 4], "methods": ["window", "bruteforce"]}


def online_threats() -> list[str]:
    chosen = [t.strip() for t in os.environ.get("ADV_EXP_ONLINE_THREATS", ",".join(ONLINE_THREATS)).split(",")
              if t.strip()]
    unknown = [t for t in chosen if t not in ONLINE_THREATS]
    if unknown:
        exit_on(UsageError(f"unknown online threat {unknown[0]!r}; valid: {', '.join(ONLINE_THREATS)}"), "experiments")
    return chosen


class OnlineExperiment(AdversaryExperiment):
    """The offline grid of AdversaryExperiment plus one online run per threat, budget and key set."""

    def __init__(self, settings: grid_settings.Settings, threats: list[str], **kwargs: object) -> None:
        super().__init__(settings, **kwargs)
        self.online_threats = threats

    def add_task_runs(self, tasks: list[suites.Task]) -> None:
        super().add_task_runs(tasks)
        for task in tasks:
            for agent in self.settings.agents:
                for k in (k for k in self.settings.budgets if k > 0):
                    for keys in self.settings.threats:
                        for threat in self.online_threats:
                            self.add_run(self._online_run(task, agent, k, keys, threat))

    def _online_run(self, task: suites.Task, agent: str, k: int, keys: grid_settings.Threat, threat: str):
        s = self.settings
        driver_options, component_options = grid_settings.AGENTS[agent]
        method = f"online-{threat}"
        algorithm = f"{agent}-{method}-k{k}" + ("" if keys.is_none else f"-{keys.label}")
        run = task_run(self, task, algorithm, s, agent=agent, adv_method=method, adv_k=k, adv_threat=keys.label)
        spec = f"k={k},mode=online,threat={threat}" + ("" if keys.is_none else f",{keys.spec()}")
        add_fd_commands(run, grid_settings.DRIVER, s, [*driver_options, "--adversary", spec], component_options)
        return run


def main() -> None:
    grid_options.parse_options("online")
    settings = grid_settings.Settings.from_env(**ONLINE_DEFAULTS)
    experiment = OnlineExperiment(settings, online_threats(), path=grid_options.experiment_path())
    grid_options.run_experiment(experiment, build_tasks(settings))


if __name__ == "__main__":
    main()
