"""Command-line options of the experiment scripts, added to lab's ARGPARSER beside ``--all`` and step names.

Each option sets its ``ADV_EXP_*`` environment variable, so Slurm step jobs (which re-run the script with a
step name only, with those variables exported) build the same experiment.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path
from typing import Collection

from lab.experiment import ARGPARSER, Experiment

from adversarial_translate.errors import UsageError, exit_on

import grid_settings

OPTIONS = {  # option -> (variable, help)
    "--suite": ("SUITE", "comma-separated domains or domain:problem"),
    "--budgets": ("BUDGETS", "comma-separated budgets k (0 = the unattacked agent)"),
    "--methods": ("METHODS", "comma-separated attack methods"),
    "--agents": ("AGENTS", f"comma-separated agents of {sorted(grid_settings.AGENTS)}"),
    "--time-limit": ("TIME_LIMIT", "seconds per run (FD's --overall-time-limit)"),
    "--memory-limit": ("MEMORY_LIMIT", "MiB per run (FD's --overall-memory-limit)"),
    "--attack-share": ("ATTACK_SHARE", "share of the time limit the attack may use"),
    "--adversary-planner": ("ADVERSARY_PLANNER", "planner keys of the adversary, ';'-separated"),
    "--tasks-per-domain": ("TASKS_PER_DOMAIN", "keep the N tasks the agent solves fastest (0: all)"),
    "--baseline-time": ("BASELINE_TIME", "keep tasks the agent solves within S seconds (shared TSV; 0: all)"),
    "--processes": ("PROCESSES", "local parallel runs"),
    "--environment": ("ENVIRONMENT", "local or slurm"),
    "--jobs": ("JOBS", "parallel planner calls inside one attack"),
    "--threats": ("THREATS", "';'-separated threat models, each comma-separated threat-model keys of the "
                  "adversary (keep=solvable;surface=(drive-truck * * *)) or none"),
    "--spec": ("SPEC", "the attack's SPEC without k (robustness suites)"),
    "--out": ("OUT", "output directory (robustness suites)"),
    "--planners": ("PLANNERS", "';'-separated planners: known names, FD aliases, search strings, NAME=CONFIG, or "
                   "NAME=TEMPLATE with {domain} {problem} {plan} (planner robustness)"),
    "--robustness-suites": ("ROBUSTNESS_SUITES", "the --out folder of make-robustness-suite (planner robustness)"),
    "--online-threats": ("ONLINE_THREATS", "comma-separated online threat models: informed, agent-heuristic, "
                         "blackbox (online grid)"),
    "--name": ("NAME", "experiment name (directory under the data dir)"),
    "--merge": ("MERGE", "comma-separated evaluation dirs of other grids to merge before the reports"),
}
FLAGS = {  # option -> (variable, help): set to 1 when given
    "--overwrite": ("OVERWRITE", "replace existing experiment and evaluation directories without asking"),
}


def parse_options(default_name: str, only: Collection[str] | None = None,
                  help_of: dict[str, str] | None = None) -> None:
    """Add our options (those in *only*, if given; help texts from *help_of* first) to lab's parser, export the
    given ones as ADV_EXP_* variables."""
    options = {o: (var, (help_of or {}).get(o, text)) for o, (var, text) in OPTIONS.items()
               if only is None or o in only}
    for option, (var, help_text) in options.items():
        ARGPARSER.add_argument(option, dest=var.lower(), default=None, help=f"{help_text} [ADV_EXP_{var}]")
    for option, (var, help_text) in FLAGS.items():
        ARGPARSER.add_argument(option, dest=var.lower(), action="store_true", help=f"{help_text} [ADV_EXP_{var}=1]")
    args, _ = ARGPARSER.parse_known_args()
    for option, (var, _) in options.items():
        value = getattr(args, var.lower())
        if value is not None:
            os.environ[f"ADV_EXP_{var}"] = str(value)
    for option, (var, _) in FLAGS.items():
        if getattr(args, var.lower()):
            os.environ[f"ADV_EXP_{var}"] = "1"
    os.environ.setdefault("ADV_EXP_NAME", default_name)


def clear_or_refuse(exp) -> None:
    """lab asks before it replaces an existing experiment (build step) or evaluation directory (fetch
    step); with no terminal to answer, that question ends in EOFError. --overwrite answers yes (the
    directories are removed first); without it and without a terminal, one line and exit 36."""
    args, _ = ARGPARSER.parse_known_args()
    names = {step.name for step in exp.steps} if args.run_all_steps else {
        exp.steps[int(s) - 1].name if s.isdigit() and 0 < int(s) <= len(exp.steps) else s for s in args.steps}
    existing = [Path(path) for step, path in (("build", exp.path), ("fetch", exp.eval_dir))
                if step in names and Path(path).exists()]
    if not existing:
        return
    if os.environ.get("ADV_EXP_OVERWRITE") == "1":
        for path in existing:
            shutil.rmtree(path)
    elif not sys.stdin.isatty():
        exit_on(UsageError(f"{existing[0]} exists; pass --overwrite to replace it (there is no terminal to ask)"),
                "experiments")


def experiment_path() -> str:
    """ADV_EXP_DATA_DIR (default experiments/data) / ADV_EXP_NAME."""
    data = Path(os.environ.get("ADV_EXP_DATA_DIR", grid_settings.DATA_DIR))
    return str(data / os.environ["ADV_EXP_NAME"])


def run_experiment(exp: Experiment, tasks: list, **steps: object) -> None:
    """Add the runs of *tasks* and the standard steps (*steps*: their options), refuse to replace directories
    without --overwrite, run the steps asked for."""
    exp.add_task_runs(tasks)
    exp.add_standard_steps(**steps)
    clear_or_refuse(exp)
    exp.run_steps()
