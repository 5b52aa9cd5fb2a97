#! /usr/bin/env python
"""Planner robustness: N planners on the original tasks and on their attacked copies (robustness suites).

    ./make-robustness-suite.py gripper blocks --k 1,2 --spec pddl=positive --out suites
    .venv/bin/python experiments/planner_robustness.py --robustness-suites suites \\
        --planners "lama-first;lazy-greedy-ff;astar(lmcut());pyperplan" --all

Every ``<suite>-k<K>/manifest.json`` under ``--robustness-suites`` is a budget K of a suite: its attacked tasks
(status done) run as ``<planner>@k<K>``, the originals (the manifest's source folder, the same domain and
problem names) once as ``<planner>@k0``. FD configurations run FD's own driver (the installed one, unattacked)
under FD's limits; external planners run their template under lab's. Plans are validated against the run's
PDDL (the attacked task for attacked runs). Reports: ``absolute`` (lab's table), ``comparison`` (each planner
at k = 0 beside itself at every K), ``scatter-cost-<planner>-k<K>`` (original against attacked cost) and
``robustness`` (the ranking, ``robustness.md`` and ``robustness.json``). Data: experiments/data/<name>[-eval]/
(name: --name, default planner-robustness).
"""

from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from downward.reports.absolute import AbsoluteReport  # noqa: E402
from downward.reports.compare import ComparativeReport  # noqa: E402
from downward.reports.scatter import ScatterPlotReport  # noqa: E402
from downward.suites import Task  # noqa: E402
from lab.experiment import Experiment, Run  # noqa: E402

import derive  # noqa: E402
import grid_options  # noqa: E402
import grid_settings  # noqa: E402
import parsers  # noqa: E402
import planners  # noqa: E402
import reports  # noqa: E402
from adversarial_translate.benchmarks import domain_file  # noqa: E402
from adversarial_translate.errors import UsageError, exit_on  # noqa: E402
from adversarial_translate.export.suite_writer import MANIFEST  # noqa: E402
from grid_experiment import add_fd_commands, add_planner_commands, add_run_steps, task_run  # noqa: E402
from slurm_env import make_environment  # noqa: E402

OPTIONS = {"--suite", "--budgets", "--time-limit", "--memory-limit", "--processes", "--environment", "--name",
           "--planners", "--robustness-suites"}
HELP = {"--suite": "comma-separated SUITE or SUITE:PROBLEM to keep (default: all of the robustness suites)",
        "--budgets": "comma-separated budgets K to keep (default: all of the robustness suites)",
        "--planners": grid_options.OPTIONS["--planners"][1].replace("(planner robustness)", "(default: ")
        + ";".join(planners.DEFAULT_PLANNERS) + ")"}
DEFAULTS = {"suite": [], "budgets": [], "time_limit": 300, "memory_limit": 3584}
ABSOLUTE_ATTRIBUTES = ["coverage", "cost", "cost_increase", "proved_unsolvable", "certified_unsolvable", "gave_up",
                       "planner_time", "invalid_plan", "adv_removed", "error"]
COMPARED_ATTRIBUTES = ["coverage", "cost", "planner_time", "proved_unsolvable", "invalid_plan"]


@dataclass(frozen=True)
class AttackedSuite:
    """One folder of a robustness suite: a suite at one budget, with its manifest's task entries."""

    folder: Path
    source: Path
    suite: str
    k: int
    entries: dict


def read_suites(root: Path, settings: grid_settings.Settings) -> list[AttackedSuite]:
    """Every ``<suite>-k<K>/manifest.json`` under *root*, of the budgets and suites the settings keep."""
    found = []
    wanted = {e.split(":")[0] for e in settings.suite}
    for manifest in sorted(root.glob(f"*/{MANIFEST}")):
        try:
            data = json.loads(manifest.read_text())
            suite = AttackedSuite(manifest.parent, Path(data["source"]), str(data["suite"]), int(data["k"]),
                                  dict(data["tasks"]))
        except (ValueError, KeyError, TypeError) as error:
            raise UsageError(f"{manifest} is not a robustness suite's manifest ({type(error).__name__}: "
                             f"{error})") from None
        if suite.k == 0:  # the originals are the k = 0 runs
            continue
        if (not settings.budgets or suite.k in settings.budgets) and (not wanted or suite.suite in wanted):
            if not suite.source.is_dir():
                raise UsageError(f"{manifest}: its source folder {suite.source} is missing")
            found.append(suite)
    if not found:
        raise UsageError(f"no robustness suite (*/{MANIFEST}) under {root} for the suites and budgets asked for")
    return found


def _kept(settings: grid_settings.Settings, suite: str, problem: str) -> bool:
    """--suite keeps a whole suite or one SUITE:PROBLEM (with or without .pddl)."""
    entries = settings.suite
    return not entries or suite in entries or any(e in (f"{suite}:{problem}", f"{suite}:{Path(problem).stem}")
                                                  for e in entries)


def build_tasks(suites: list[AttackedSuite], settings: grid_settings.Settings) -> list[Task]:
    """The originals (k = 0, each once) and the attacked tasks the manifests call done, under the original
    suite and problem names, with the manifest's figures as properties of the attacked ones."""
    tasks: dict[tuple[str, str, int], Task] = {}
    for suite in suites:
        for problem, entry in sorted(suite.entries.items()):
            if not _kept(settings, suite.suite, problem):
                continue
            original = suite.source / problem
            tasks.setdefault((suite.suite, problem, 0), Task(suite.suite, problem, problem_file=original,
                                                             domain_file=domain_file(original),
                                                             properties={"adv_k": 0}))
            if entry.get("status") != "done":
                continue
            attacked = suite.folder / problem
            properties = {"adv_k": suite.k, "adv_method": entry.get("method"),
                          "adv_removed": len(entry.get("removed") or []),
                          "certified_unsolvable": int(bool(entry.get("certified_unsolvable"))),
                          "attacked_unsolvable": entry.get("attacked_unsolvable"),
                          "attacked_optimum": entry.get("attacked_optimum"), "suite_folder": str(suite.folder)}
            tasks[(suite.suite, problem, suite.k)] = Task(suite.suite, problem, problem_file=attacked,
                                                          domain_file=domain_file(attacked), properties=properties)
    if not tasks:
        raise UsageError("no task of the robustness suites is kept by --suite")
    return [tasks[key] for key in sorted(tasks)]


class RobustnessExperiment(Experiment):
    """lab's Experiment running every planner on every original and attacked task."""

    def __init__(self, settings: grid_settings.Settings, configs: list[planners.Planner],
                 path: str | None = None) -> None:
        super().__init__(path=path, environment=make_environment(settings.environment, settings.processes,
                                                                 settings.memory_limit))
        self.settings = settings
        self.planners = configs
        self.add_resource("validator", grid_settings.EXPERIMENTS_DIR / "validate_plan.py", "validate_plan.py")
        self.add_resource("external_runner", grid_settings.EXPERIMENTS_DIR / "run_external.py", "run_external.py")
        for parser in parsers.planner_parsers():
            self.add_parser(parser)
        self.set_property("settings", settings.as_property())
        self.set_property("planners", {p.name: p.properties() for p in configs})

    def add_task_runs(self, tasks: list[Task]) -> None:
        for task in tasks:
            for planner in self.planners:
                self.add_run(self._make_run(task, planner))

    def _make_run(self, task: Task, planner: planners.Planner) -> Run:
        s = self.settings
        run = task_run(self, task, f"{planner.name}@k{task.properties['adv_k']}", s, agent=planner.name,
                       **planner.properties())
        if planner.kind == "fd":
            from adversarial_translate.fd_install import downward_root

            add_fd_commands(run, downward_root() / "fast-downward.py", s, list(planner.driver_options),
                            list(planner.component_options))
        else:  # lab's limits are the only ones
            add_planner_commands(run, [sys.executable, "{external_runner}", planner.shell_command()], s.time_limit,
                                 s.memory_limit, wall_time_limit=s.time_limit + planners.WALL_SLACK_S)
        return run

    def budgets(self) -> dict[int, set[tuple[str, str]]]:
        """Budget K > 0 -> the (suite, problem) pairs attacked at K."""
        tasks: dict[int, set[tuple[str, str]]] = {}
        for run in self.runs:
            k = run.properties["adv_k"]
            if k > 0:
                tasks.setdefault(k, set()).add((run.properties["domain"], run.properties["problem"]))
        return dict(sorted(tasks.items()))

    def add_standard_steps(self) -> None:
        """build, start, parse, fetch, derive (the k = 0 run's cost beside each), and the reports."""
        add_run_steps(self)
        self.add_step("derive", derive.add_derived, self.eval_dir)
        budgets = self.budgets()
        names = [p.name for p in self.planners]
        order = [f"{name}@k{k}" for name in names for k in [0, *budgets]]
        self.add_report(AbsoluteReport(attributes=ABSOLUTE_ATTRIBUTES, filter_algorithm=order), name="absolute")
        pairs = [(f"{name}@k0", f"{name}@k{k}") for k in budgets for name in names]
        self.add_report(ComparativeReport(pairs, attributes=COMPARED_ATTRIBUTES), name="comparison")
        for k, attacked in budgets.items():
            for name in names:
                self.add_report(ScatterPlotReport(
                    attributes=["cost"], filter_algorithm=[f"{name}@k0", f"{name}@k{k}"],
                    filter=lambda run, attacked=attacked: (run["domain"], run["problem"]) in attacked,
                    get_category=lambda run1, run2: run1["domain"], title=f"{name}: cost, k = 0 against k = {k}",
                    xlabel="original task", ylabel=f"attacked task (k = {k})"), name=f"scatter-cost-{name}-k{k}")
        self.add_report(reports.RobustnessRanking(), name="robustness")


def main() -> None:
    grid_options.parse_options("planner-robustness", only=OPTIONS, help_of=HELP)
    settings = grid_settings.Settings.from_env(**DEFAULTS)
    root = os.environ.get("ADV_EXP_ROBUSTNESS_SUITES")
    try:
        if not root or not Path(root).is_dir():
            raise UsageError(f"--robustness-suites: no folder {root!r} (the --out of make-robustness-suite)")
        os.environ["ADV_EXP_ROBUSTNESS_SUITES"] = str(Path(root).resolve())  # Slurm jobs start elsewhere
        texts = os.environ.get("ADV_EXP_PLANNERS", ";".join(planners.DEFAULT_PLANNERS)).split(";")
        try:
            configs = planners.parse_planners([t for t in texts if t.strip()])
        except ValueError as error:
            raise UsageError(f"--planners: {error}") from None
        tasks = build_tasks(read_suites(Path(root).resolve(), settings), settings)
    except UsageError as error:
        exit_on(error, "experiments")
    grid_options.run_experiment(RobustnessExperiment(settings, configs, path=grid_options.experiment_path()),
                                tasks)


if __name__ == "__main__":
    main()
