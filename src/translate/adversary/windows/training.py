"""Training tasks for window tables, without a problem generator.

`derived_tasks` makes simple tasks from one target problem, domain-independently and in memory
on its SAS task (translated once): the same initial state with a subset of the goal (sizes 1..g),
and, for variety when the goal is small, the same goals from states a short random walk away
from the initial state (reachable, so never a false start). `problem_tasks` translates a list or
directory of PDDL problems, pairing each with its own domain file when the IPC ships one.
"""

from __future__ import annotations

import copy
import itertools
import random
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from fast_downward.translate.sas_tasks import SASGoal, SASInit, SASTask

from ...errors import TranslateError
from ..core.domain import DomainInfo, read_domain
from .task_view import TaskView
from ...benchmarks import instance_domain_file
from ...translation import is_trivially_unsolvable, translate


@dataclass
class TrainingTask:
    name: str
    task: SASTask
    domain: DomainInfo | None = None


def _with(task: SASTask, goal: list[tuple[int, int]], init: list[int] | None = None) -> SASTask:
    derived = copy.copy(task)
    derived.goal = SASGoal(list(goal))
    if init is not None:
        # derived variables (axioms) start at their default value in any SAS task: FD derives the rest
        layers = task.variables.axiom_layers
        values = [task.init.values[var] if layers[var] >= 0 else value for var, value in enumerate(init)]
        derived.init = SASInit(values)
    return derived


def goal_subsets(size: int, count: int, max_size: int, rng: random.Random) -> list[tuple[int, ...]]:
    """Up to `count` distinct index subsets of sizes 1..max_size, smaller first, sampled evenly."""
    chosen: list[tuple[int, ...]] = []
    sizes = list(range(1, min(max_size, size) + 1))
    per_size = max(1, -(-count // max(1, len(sizes))))
    for subset_size in sizes:
        all_subsets = list(itertools.combinations(range(size), subset_size)) if size <= 12 else None
        if all_subsets is not None:
            rng.shuffle(all_subsets)
            chosen.extend(all_subsets[:per_size])
        else:
            seen: set[tuple[int, ...]] = set()
            for _ in range(per_size * 4):
                seen.add(tuple(sorted(rng.sample(range(size), subset_size))))
                if len(seen) >= per_size:
                    break
            chosen.extend(sorted(seen))
    rng.shuffle(chosen)
    return chosen[:count]


def random_walk(view: TaskView, steps: int, rng: random.Random) -> tuple[int, ...]:
    state = view.init
    for _ in range(steps):
        ops = list(view.applicable(state))
        if not ops:
            break
        state = view.successor(state, rng.choice(ops))
    return state


def derived_tasks(task: SASTask, count: int, max_goal_size: int, seed: int,
                  name: str = "derived") -> list[TrainingTask]:
    """`count` simple tasks from `task`: goal subsets, then goal subsets from walked-to states."""
    rng = random.Random(seed)
    goal = list(task.goal.pairs)
    subsets = goal_subsets(len(goal), count, max_goal_size, rng)
    tasks = [TrainingTask(f"{name}:goal{{{','.join(map(str, s))}}}", _with(task, [goal[i] for i in s]))
             for s in subsets]
    if len(tasks) < count and task.operators:
        view = TaskView(task)
        attempts = 0
        while len(tasks) < count and attempts < 4 * count:
            attempts += 1
            steps = rng.randint(1, 6)
            start = random_walk(view, steps, rng)
            subset = rng.choice(subsets) if subsets else ()
            goal_part = [goal[i] for i in subset]
            if all(start[var] == value for var, value in goal_part):
                continue
            tasks.append(TrainingTask(f"{name}:walk{steps}-{attempts}:goal{{{','.join(map(str, subset))}}}",
                                      _with(task, goal_part, list(start))))
    return tasks


def problem_files(paths: list[Path]) -> list[Path]:
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            files.extend(sorted(p for p in path.glob("*.pddl") if "domain" not in p.name))
        else:
            files.append(path)
    return files


def problem_tasks(domain: Path, paths: list[Path], count: int, seed: int,
                  errors: list[str]) -> Iterator[TrainingTask]:
    """Translate up to `count` problems (sampled with `seed` when there are more); failures go
    to `errors` and are skipped."""
    files = problem_files(paths)
    if len(files) > count:
        files = sorted(random.Random(seed).sample(files, count))
    for problem in files:
        domain_file = instance_domain_file(problem) or domain
        try:
            task = translate(domain_file, problem)
        except TranslateError as error:
            errors.append(str(error))
            continue
        if is_trivially_unsolvable(task):
            errors.append(f"{problem}: the translator proved it unsolvable")
            continue
        info = read_domain(domain_file) if domain_file != domain else None
        yield TrainingTask(problem.name, task, info)
