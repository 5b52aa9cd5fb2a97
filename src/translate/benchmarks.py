"""Where the IPC benchmarks are (lab's DOWNWARD_BENCHMARKS, else ../shared/benchmarks beside the
repository) and which domain file belongs to a problem: the one rule, after downward-benchmarks'
naming (a shared `domain.pddl`, or a per-instance file such as `p01-domain.pddl`). Also the
Stackelberg-planning families (`stackelberg-aaai18/`) by short name, and their tasks."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable

REPO = Path(__file__).resolve().parents[2]
STACKELBERG_FOLDER = "stackelberg-aaai18"
SHORT_NAMES = {
    **{f"nomystery-tc{n}": f"aaai18-no-mystery-robustness-rs42-tc{n}" for n in (1, 2, 4, 8)},
    **{f"transport-tc{n}": f"aaai18-transport-opt14-strips-robustness-rs42-tc{n}" for n in (1, 4)},
}


def benchmarks_root() -> Path | None:
    env = os.environ.get("DOWNWARD_BENCHMARKS")
    for candidate in ([Path(env)] if env else []) + [REPO.parent / "shared" / "benchmarks"]:
        if candidate.is_dir():
            return candidate.resolve()
    return None


def _instance_names(problem: Path) -> list[str]:
    """The per-instance domain file names the IPC collections use, most specific first."""
    stem, name = problem.stem, problem.name
    return list(dict.fromkeys([f"{stem}-domain.pddl", f"{name[:3]}-domain.pddl",
                               f"{stem.split('-')[0]}-domain.pddl", f"domain_{name}", f"domain-{name}"]))


def instance_domain_file(problem: Path) -> Path | None:
    """The domain file written for this one problem, if there is one beside it."""
    return next((problem.parent / n for n in _instance_names(problem) if (problem.parent / n).is_file()), None)


def domain_file(problem: Path) -> Path:
    """The domain of a benchmark problem: `domain.pddl` beside it, else its per-instance file."""
    shared = problem.parent / "domain.pddl"
    found = shared if shared.is_file() else instance_domain_file(problem)
    if found is None:
        raise FileNotFoundError(f"no domain file for {problem}")
    return found


def family_folder(family: str, root: Path) -> Path:
    """The folder of a benchmark family: a folder under `root` or its `stackelberg-aaai18/`, or a short name."""
    name = SHORT_NAMES.get(family, family)
    folder = next((f for f in (root / name, root / STACKELBERG_FOLDER / name) if f.is_dir()), None)
    if folder is None:
        raise ValueError(f"no benchmark family {family!r} under {root}")
    return folder


def suite_problems(folder: Path) -> list[Path]:
    """The problems of a downward-benchmarks suite folder, by lab's rule: `*.pddl` not named `*domain*`."""
    return sorted(p for p in folder.glob("*.pddl") if "domain" not in p.name)


def suite_tasks(specs: Iterable[str], root: Path) -> list[tuple[str, Path, Path]]:
    """(name, domain, problem) for each FAMILY[:PROBLEM] spec, every problem of the family without one.

    FAMILY is a folder under `root` or its `stackelberg-aaai18/`, or a short name (`nomystery-tc1`)."""
    tasks = []
    for spec in specs:
        family, _, problem = spec.partition(":")
        folder = family_folder(family, root)
        domain = folder / "domain.pddl"
        if not domain.is_file():
            raise ValueError(f"family {family!r} has no domain.pddl")
        if problem:
            problems = [folder / (problem if problem.endswith(".pddl") else f"{problem}.pddl")]
            if not problems[0].is_file():
                raise ValueError(f"no problem {problem!r} in family {family!r}")
        else:
            problems = suite_problems(folder)
        tasks += [(f"{family}:{p.stem}", domain, p) for p in problems]
    return tasks
