"""Benchmark tasks: where the IPC benchmarks are and which instances the scripts use."""

from __future__ import annotations

import signal
from pathlib import Path

from adversarial_translate.adversary.oracle.processes import stop_all_calls
from adversarial_translate.benchmarks import REPO, domain_file, suite_problems  # noqa: F401 (scripts import them from here)
from adversarial_translate.benchmarks import benchmarks_root as find_benchmarks

PAPER_DOMAINS = ("barman-opt14-strips", "floortile-opt14-strips", "hiking-opt14-strips",
                 "tetris-opt14-strips", "airport", "openstacks-opt14-strips",
                 "data-network-opt18-strips")


def end_calls_on_signals() -> None:
    """SIGINT, SIGTERM or SIGHUP ends every planner call the script started, then the script (SIGINT as
    KeyboardInterrupt, the others exit 128 + N), so that stopping a long in-process run leaves no FD search
    behind (one SIGTERMed keep_solvable.py left a lama-first witness search running 43 CPU minutes at 13 GB)."""

    def end(signum, frame) -> None:
        stop_all_calls()
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise SystemExit(128 + signum)

    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, end)


def benchmarks_root() -> Path:
    root = find_benchmarks()
    if root is None:
        raise SystemExit("IPC benchmarks not found: set DOWNWARD_BENCHMARKS")
    return root


def problems(domain: str, count: int | None = None) -> list[Path]:
    """The problem files of a benchmark domain, in name order."""
    found = suite_problems(benchmarks_root() / domain)
    return found[:count] if count else found


# The paper's agent: FD's lazy greedy search with h^FF and h^cea, both preferred (its own baseline config "ffcea").
AGENT = ("--evaluator", "hff=ff()", "--evaluator", "hcea=cea()",
         "--search", "lazy_greedy([hff, hcea], preferred=[hff, hcea])")


def _baseline_rows() -> list[dict[str, str]]:
    """The shared baseline sweep (one row per domain, problem and agent config), by column name."""
    sweep = benchmarks_root() / "agent-baseline-20s.tsv"
    if not sweep.is_file():
        return []
    header, *lines = sweep.read_text().splitlines()
    return [dict(zip(header.split("\t"), line.split("\t"))) for line in lines]


def smallest_problems(domain: str, count: int) -> list[Path]:
    """The `count` problems with the fewest grounded operators (from the shared baseline sweep
    when it lists them, else by file size)."""
    operators = {r["problem"]: int(r["operators"]) for r in _baseline_rows()
                 if r["domain"] == domain and r.get("operators", "").isdigit()}
    found = problems(domain)
    return sorted(found, key=lambda p: (operators.get(p.name, 10**9), p.stat().st_size, p.name))[:count]


def solved_instances(domain: str, count: int) -> list[Path]:
    """Up to `count` problems the baseline sweep lists as solved by the paper's agent, fastest first."""
    fast = sorted((float(r["time_s"]), r["problem"]) for r in _baseline_rows()
                  if r["domain"] == domain and r["config"] == "ffcea" and r["solved"] == "1")
    return [benchmarks_root() / domain / name for _, name in fast[:count]]


def translate_task(problem: Path):
    """The SAS task of a benchmark problem, translated once with FD's translator API; from then on the
    process collects garbage as the commands do (gc_tuning), so in-process attacks take the user's time."""
    from adversarial_translate.gc_tuning import collect_less_often
    from adversarial_translate.translation import translate

    collect_less_often()
    return translate(domain_file(problem), problem)


def add_variants(parser, variants: list[str], methods: dict[str, str], chosen: list[str]) -> None:
    """--variant NAME=KEYS: one more method to measure, added to `methods` and to the `chosen` list."""
    for variant in variants:
        name, _, keys = variant.partition("=")
        if not name or not keys or name in methods:
            parser.error(f"--variant {variant!r}: give NAME=KEYS with a new NAME")
        methods[name] = keys
        chosen.append(name)
