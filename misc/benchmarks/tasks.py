"""Benchmark tasks: where the IPC benchmarks are and which instances the scripts use."""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PAPER_DOMAINS = ("barman-opt14-strips", "floortile-opt14-strips", "hiking-opt14-strips",
                 "tetris-opt14-strips", "airport", "openstacks-opt14-strips",
                 "data-network-opt18-strips")


def benchmarks_root() -> Path:
    """DOWNWARD_BENCHMARKS (lab's convention), else ../shared/benchmarks beside the repository."""
    env = os.environ.get("DOWNWARD_BENCHMARKS")
    for candidate in ([Path(env)] if env else []) + [REPO.parent / "shared" / "benchmarks"]:
        if candidate.is_dir():
            return candidate
    raise SystemExit("IPC benchmarks not found: set DOWNWARD_BENCHMARKS")


def domain_file(problem: Path) -> Path:
    """The domain file of a problem, by the naming rules of the downward-benchmarks collection."""
    for name in ("domain.pddl", f"{problem.stem}-domain.pddl", f"{problem.name[:3]}-domain.pddl",
                 f"domain_{problem.name}", f"domain-{problem.name}"):
        if (problem.parent / name).is_file():
            return problem.parent / name
    raise FileNotFoundError(f"no domain file for {problem}")


def problems(domain: str, count: int | None = None) -> list[Path]:
    """The problem files of a benchmark domain, in name order."""
    folder = benchmarks_root() / domain
    found = sorted(p for p in folder.glob("*.pddl") if "domain" not in p.name)
    return found[:count] if count else found


def smallest_problems(domain: str, count: int) -> list[Path]:
    """The `count` problems with the fewest grounded operators (from the shared baseline sweep
    when it lists them, else by file size)."""
    sweep = benchmarks_root() / "agent-baseline-20s.tsv"
    operators: dict[str, int] = {}
    if sweep.is_file():
        rows = [line.split("\t") for line in sweep.read_text().splitlines()[1:]]
        operators = {r[1]: int(r[4]) for r in rows if r[0] == domain and r[4].isdigit()}
    found = problems(domain)
    return sorted(found, key=lambda p: (operators.get(p.name, 10**9), p.stat().st_size, p.name))[:count]


def translate_task(problem: Path):
    """The SAS task of a benchmark problem, translated once with FD's translator API."""
    import contextlib
    import io

    from fast_downward.translate import options

    from adversarial_translate.hook import translate

    domain = domain_file(problem)
    options.set_options([str(domain), str(problem)])
    with contextlib.redirect_stdout(io.StringIO()):
        return translate(str(domain), str(problem))
