"""The experiment: lab's generic Experiment running our fast-downward.py (command ``planner``) and the plan
validator (command ``validate``) on every (task, agent, method, budget), with FD's parsers and ours, the
derive step and the reports.

Algorithms are named ``<agent>-k0`` (the unattacked agent: FD's driver without ``--adversary``) and
``<agent>-<method>-k<k>``, with ``-<threat model>`` appended for a threat model other than none (each of
``--threats`` is a dimension). Run properties set at build time: ``agent``, ``adv_method``, ``adv_k``,
``adv_threat`` (the threat model's label, ``none`` for k=0), ``time_limit``, ``memory_limit``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from downward import suites
from downward.reports.absolute import AbsoluteReport
from lab.experiment import Experiment, Run

import derive
import parsers
import grid_settings
from adversarial_translate.errors import UsageError, exit_on
import reports
from slurm_env import make_environment

ABSOLUTE_ATTRIBUTES = [
    "coverage", "cost", "cost_increase", "adv_success", "adv_made_unsolvable", "proved_unsolvable", "gave_up",
    "adv_removed", "adv_time", "adv_unsolvable", "adv_timed_out", "adv_fallback", "invalid_plan",
    "val_uses_removed", "adv_budget_used", "adv_witness_cost", "planner_time", "error",
]


def method_keys() -> dict[str, set[str]]:
    """Method -> the SPEC keys it accepts beyond the common ones."""
    from adversarial_translate.adversary import methods

    return {name: {key.name for key in methods.method_keys(name)} for name in methods.METHOD_NAMES}


def adversary_spec(method: str, k: int, settings: grid_settings.Settings,
                   threat: grid_settings.Threat | None = None) -> str:
    """The ``--adversary`` SPEC of one run: budget, method, the attack's time share, the threat model's keys,
    planner keys it accepts."""
    accepted = method_keys().get(method, set())
    parts = [f"k={k}", f"method={method}", f"time-limit={max(1, int(settings.time_limit * settings.attack_share))}"]
    if threat is not None and not threat.is_none:
        parts.append(threat.spec())
    for item in settings.adversary_planner.split(";"):
        key = item.split("=", 1)[0].strip()
        if item.strip() and key in accepted:
            parts.append(item.strip())
    if "jobs" in accepted:
        parts.append(f"jobs={settings.jobs}")
    return ",".join(parts)


def threat_methods(methods: list[str], threat: grid_settings.Threat) -> list[str]:
    """The methods that take this threat model (all for none; others skipped with a message)."""
    from adversarial_translate.adversary.methods import method_class

    if threat.is_none:
        return methods
    kept = [m for m in methods if method_class(m).units]
    for skipped in sorted(set(methods) - set(kept)):
        print(f"experiments: method {skipped!r} takes no threat-model keys; skipped for {threat.label}",
              file=sys.stderr)
    return kept


class AdversaryExperiment(Experiment):
    """lab's Experiment for attacks on FD agents (FastDownwardExperiment wants an FD checkout and build)."""

    def __init__(self, settings: grid_settings.Settings, path: str | None = None) -> None:
        env = make_environment(settings.environment, settings.processes, settings.memory_limit)
        super().__init__(path=path, environment=env)
        self.settings = settings
        self.add_resource("validator", grid_settings.EXPERIMENTS_DIR / "validate_plan.py", "validate_plan.py")
        for parser in parsers.all_parsers():
            self.add_parser(parser)
        self.set_property("settings", settings.as_property())

    def add_task_runs(self, tasks: list[suites.Task]) -> None:
        """One run per task x agent x (k=0, and every threat model x method x k>0)."""
        from adversarial_translate.adversary.attack import parse as parse_spec

        methods = grid_settings.available_methods(self.settings.methods)
        attacks = [(threat, method) for threat in self.settings.threats for method in threat_methods(methods, threat)]
        for threat, method in attacks:  # a bad key for a method: said before any run is built
            try:
                parse_spec(adversary_spec(method, 1, self.settings, threat))
            except ValueError as error:
                exit_on(UsageError(f"threat model {threat.label} with method {method}: {error}"), "experiments")
        none = grid_settings.Threat(grid_settings.NO_THREAT)
        for task in tasks:
            for agent in self.settings.agents:
                for k in self.settings.budgets:
                    for threat, method in ([(none, "none")] if k == 0 else attacks):
                        self.add_run(self._make_run(task, agent, method, k, threat))

    def _make_run(self, task: suites.Task, agent: str, method: str, k: int, threat: grid_settings.Threat) -> Run:
        s = self.settings
        driver_options, component_options = grid_settings.AGENTS[agent]
        algorithm = f"{agent}-k0" if k == 0 else f"{agent}-{method}-k{k}"
        if not threat.is_none:
            algorithm += f"-{threat.label}"
        run = task_run(self, task, algorithm, s, agent=agent, adv_method=method, adv_k=k, adv_threat=threat.label)
        attack = ["--adversary", adversary_spec(method, k, s, threat)] if k > 0 else []
        add_fd_commands(run, grid_settings.DRIVER, s, [*driver_options, *attack], component_options)
        return run

    def add_standard_steps(self, merge_from: list[str] | None = None) -> None:
        """build, start, parse, fetch (then merge the evaluation dirs *merge_from*, e.g. another method's grid),
        derive, and the reports (HTML, PNG, Markdown + summary.json)."""
        add_run_steps(self)
        for index, src in enumerate(merge_from or [], start=1):
            self.add_fetcher(src=src, dest=self.eval_dir, merge=True, name=f"merge-{index}")
        self.add_step("derive", derive.add_derived, self.eval_dir)
        self.add_report(AbsoluteReport(attributes=ABSOLUTE_ATTRIBUTES), name="absolute")
        self.add_report(reports.SuccessPlot(suite=self.settings.suite), name="success-vs-budget")
        self.add_report(reports.AdversaryTables(suite=self.settings.suite), name="adversary-tables")


def task_run(exp: Experiment, task: suites.Task, algorithm: str, settings: grid_settings.Settings,
             **properties: object) -> Run:
    """A run of *task* named *algorithm*: the domain and problem as resources {domain} and {problem}, the task's
    properties, *properties*, the limits and the id."""
    run = Run(exp)
    run.add_resource("domain", task.domain_file, "domain.pddl", symlink=True)
    run.add_resource("problem", task.problem_file, "problem.pddl", symlink=True)
    for key, value in {**task.properties, "algorithm": algorithm, **properties, "time_limit": settings.time_limit,
                       "memory_limit": settings.memory_limit, "id": [algorithm, task.domain, task.problem]}.items():
        run.set_property(key, value)
    return run


def add_fd_commands(run: Run, driver: Path, settings: grid_settings.Settings, driver_options: list[str],
                    component_options: list[str]) -> None:
    """The commands ``planner`` (an FD driver, *driver*, under FD's own limits, lab's a safety net above them)
    and ``validate`` (the plan against the run's PDDL; the experiment has the ``validator`` resource)."""
    command = [sys.executable, str(driver), "--overall-time-limit", f"{settings.time_limit}s",
               "--overall-memory-limit", f"{settings.memory_limit}M", *driver_options,
               "{domain}", "{problem}", *component_options]
    add_planner_commands(run, command, settings.time_limit + grid_settings.LAB_TIME_SLACK_S,
                         settings.memory_limit + grid_settings.LAB_MEMORY_SLACK_MIB)


def add_planner_commands(run: Run, command: list[str], time_limit: int, memory_limit: int,
                         wall_time_limit: int | None = None) -> None:
    """``planner`` (*command* under lab's limits) and then ``validate``, the same for every planner."""
    run.add_command("planner", command, time_limit=time_limit, wall_time_limit=wall_time_limit,
                    memory_limit=memory_limit, soft_stdout_limit=10 * 1024, hard_stdout_limit=50 * 1024)
    run.add_command("validate", [sys.executable, "{validator}", "{domain}", "{problem}"],
                    time_limit=300, memory_limit=4096)


def add_run_steps(exp: Experiment) -> None:
    """lab's steps up to the evaluation directory: build, start, parse, fetch."""
    exp.add_step("build", exp.build)
    exp.add_step("start", exp.start_runs)
    exp.add_step("parse", exp.parse)
    exp.add_fetcher(name="fetch", merge=False)


def build_tasks(settings: grid_settings.Settings, root: Path | None = None) -> list[suites.Task]:
    """The suite's tasks under the benchmarks root, restricted per domain by ``grid_settings.select_problems``."""
    root = root or grid_settings.benchmarks_root()
    tasks: list[suites.Task] = []
    for entry in settings.suite:
        if ":" in entry:
            tasks += suites.build_suite(root, [entry])
            continue
        problems = grid_settings.select_problems(root, entry, settings, settings.agents[0])
        if problems is None:
            tasks += suites.build_suite(root, [entry])
        else:
            tasks += suites.build_suite(root, [f"{entry}:{p}" for p in problems])
    for task in tasks:  # lab builds a task for any name; a missing file would fail deep in its build step
        if not (task.problem_file and Path(task.problem_file).is_file() and task.domain_file
                and Path(task.domain_file).is_file()):
            exit_on(UsageError(f"no benchmark problem {task.domain}:{task.problem} (with its domain file) "
                               f"under {root}"), "experiments")
    return tasks
