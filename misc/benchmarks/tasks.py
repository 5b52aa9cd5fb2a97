"""Benchmark tasks: where the IPC benchmarks are and which instances the scripts use."""

from __future__ import annotations

from pathlib import Path

from adversarial_translate.benchmarks import REPO, domain_file  # noqa: F401 (scripts import them from here)
from adversarial_translate.benchmarks import benchmarks_root as find_benchmarks

PAPER_DOMAINS = ("barman-opt14-strips", "floortile-opt14-strips", "hiking-opt14-strips",
                 "tetris-opt14-strips", "airport", "openstacks-opt14-strips",
                 "data-network-opt18-strips")


def benchmarks_root() -> Path:
    root = find_benchmarks()
    if root is None:
        raise SystemExit("IPC benchmarks not found: set DOWNWARD_BENCHMARKS")
    return root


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
    from adversarial_translate.translation import translate

    return translate(domain_file(problem), problem)
