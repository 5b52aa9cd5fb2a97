"""Where the IPC benchmarks are (lab's DOWNWARD_BENCHMARKS, else ../shared/benchmarks beside the
repository) and which domain file belongs to a problem: the one rule, after downward-benchmarks'
naming (a shared `domain.pddl`, or a per-instance file such as `p01-domain.pddl`)."""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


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
