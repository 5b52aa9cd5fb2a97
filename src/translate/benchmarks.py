"""Where the IPC benchmarks are (lab's DOWNWARD_BENCHMARKS, else ../shared/benchmarks beside the
repository) and which domain file belongs to a problem (the downward-benchmarks naming rules)."""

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


def domain_file(problem: Path) -> Path:
    for name in ("domain.pddl", f"{problem.stem}-domain.pddl", f"{problem.name[:3]}-domain.pddl",
                 f"domain_{problem.name}", f"domain-{problem.name}"):
        if (problem.parent / name).is_file():
            return problem.parent / name
    raise FileNotFoundError(f"no domain file for {problem}")
