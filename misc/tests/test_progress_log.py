"""Progress lines: the throttle with a fake clock, and real attacks that print them (interval 0)."""

from __future__ import annotations

import copy
import io
import re
import sys

import pytest

from adversarial_translate.adversary.attack import parse
from adversarial_translate.adversary.core import progress_log
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.core.method import AttackContext
from adversarial_translate.adversary.core.progress_log import ProgressLog
from adversarial_translate.adversary.methods.bruteforce import BruteforceMethod
from adversarial_translate.adversary.methods.exact import ExactMethod
from adversarial_translate.adversary.methods.min_unsolvable import MinUnsolvableMethod
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.windows.table_builder import BuildParameters
from adversarial_translate.adversary.windows.table_lookup import derived_table
from adversarial_translate.commands import build_window_table
from conftest import AIR_CARGO, DOMAIN, REPO, translate

DETOURS = REPO / "misc" / "tests" / "tasks" / "air-cargo-detours.pddl"


class FakeClock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_throttle_waits_one_interval_then_logs_at_most_once_per_interval():
    clock, lines, asked = FakeClock(), [], []

    def message() -> str:
        asked.append(clock.now)
        return f"step at {clock.now:g}"

    progress = ProgressLog(lines.append, interval_s=5.0, clock=clock)
    for now in (100.0, 102.0, 104.9):
        clock.now = now
        assert not progress.maybe(message)
    assert lines == [] and asked == []  # nothing before the first interval, nothing formatted
    clock.now = 105.0
    assert progress.maybe(message)
    clock.now = 109.0
    assert not progress.maybe(message)  # 4 s after the last line
    clock.now = 112.5
    assert progress.maybe(message)
    assert lines == ["Adversary progress: step at 105, 5.0s", "Adversary progress: step at 112.5, 12.5s"]
    assert progress.lines == 2


def test_throttle_without_a_log_is_silent_and_the_default_interval_is_the_module_constant(monkeypatch):
    clock = FakeClock()
    silent = ProgressLog(None, interval_s=0, clock=clock)
    assert not silent.maybe(lambda: pytest.fail("formatted without a log"))
    monkeypatch.setattr(progress_log, "INTERVAL_S", 7.0)
    assert ProgressLog(print, clock=clock).interval_s == 7.0


@pytest.fixture
def every_check(monkeypatch):
    """Interval 0: a progress line at every check, so a small real task shows them all."""
    monkeypatch.setattr(progress_log, "INTERVAL_S", 0.0)


def run(method, problem, spec: str) -> tuple[object, list[str]]:
    lines: list[str] = []
    context = AttackContext(copy.copy(translate(DOMAIN, problem)), parse(spec), Budget(None), log=lines.append)
    return method.attack(context), [line for line in lines if line.startswith(progress_log.PREFIX)]


def numbers(pattern: str, lines: list[str]) -> list[tuple[float, ...]]:
    found = [re.search(pattern, line) for line in lines]
    return [tuple(float(g) for g in match.groups()) for match in found if match]


def test_exact_reports_calls_pool_refutations_and_best_cost(every_check):
    result, lines = run(ExactMethod(), DETOURS, "k=2,method=exact")
    evidence = result.extra["evidence"]
    figures = numbers(r"^Adversary progress: exact k=2: (\d+) planner calls, (\d+) plans pooled, "
                      r"(\d+) candidates refuted, best cost (\d+) \(unattacked (\d+)\), [\d.]+s$", lines)
    assert figures, lines
    assert [f[0] for f in figures] == sorted(f[0] for f in figures)  # planner calls only grow
    assert figures[-1][0] <= evidence["planner_calls"] and figures[-1][1] <= evidence["plans_collected"]
    assert all(result.base_cost == f[4] <= f[3] <= result.extra["optimum"] for f in figures)
    assert any("relaxed landmark search" in line for line in lines)


def test_a_quick_attack_prints_no_progress_line(monkeypatch):
    monkeypatch.setattr(progress_log, "INTERVAL_S", 1e9)
    result, lines = run(ExactMethod(), DETOURS, "k=2,method=exact")
    assert lines == [] and result.extra["evidence"]["planner_calls"] >= 1


def test_min_unsolvable_reports_the_size_it_searches(every_check):
    result, lines = run(MinUnsolvableMethod(), DETOURS, "k=2,method=min-unsolvable")
    figures = numbers(r"^Adversary progress: min-unsolvable k=2: (\d+) planner calls, (\d+) plans pooled, "
                      r"(\d+) candidates refuted, searching size (\d), no relaxed landmark of size <= 2", lines)
    assert figures, lines
    assert {f[3] for f in figures} <= {1.0, 2.0}
    assert figures[-1][0] <= result.extra["evidence"]["planner_calls"]


def test_bruteforce_reports_its_scan(every_check):
    result, lines = run(BruteforceMethod(), DETOURS, "k=2,method=bruteforce,jobs=1")
    figures = numbers(r"^Adversary progress: bruteforce k=2: removal (\d) of 2, (\d+)/(\d+) plan operators "
                      r"scanned, (\d+) planner calls, most damaging so far cost (\d+) \(plan cost (\d+)\)", lines)
    assert {f[0] for f in figures} == {1.0, 2.0}, lines
    assert all(0 < f[1] <= f[2] for f in figures)
    assert figures[-1][3] <= result.extra["candidates"]["planner_calls"]


def test_a_table_built_during_an_attack_reports_tasks_and_windows(every_check):
    lines: list[str] = []
    params = BuildParameters(tasks=4, jobs=1)
    table, _ = derived_table(translate(DOMAIN, AIR_CARGO / "p02.pddl"), None, params, 2,
                             from_text(params.planner), from_text(params.fallback), Budget(None), lines.append)
    figures = numbers(r"^Adversary progress: window table: (\d+)/(\d+) tasks, (\d+) windows", lines)
    total = table.stats["tasks_used"]
    assert figures[-1] == (total, total, table.stats["windows_found"]), lines
    assert any("plan operators scanned" in line for line in lines)  # inside a task, too


def test_build_window_table_prints_progress_lines_when_stderr_is_no_terminal(every_check, capsys, tmp_path):
    out = tmp_path / "t.json"
    build_window_table.main(["--domain", str(DOMAIN), "--derive-from", str(AIR_CARGO / "p02.pddl"),
                             "--out", str(out), "--tasks", "3", "--jobs", "1"])
    captured = capsys.readouterr()
    assert "Adversary progress: window table: 3/3 tasks" in captured.out
    assert "%|" not in captured.err  # no bar either
    assert out.is_file()
    build_window_table.main(["--domain", str(DOMAIN), "--derive-from", str(AIR_CARGO / "p02.pddl"),
                             "--out", str(out), "--tasks", "3", "--jobs", "1", "--quiet"])
    assert progress_log.PREFIX not in capsys.readouterr().out


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_build_window_table_shows_a_bar_and_no_lines_on_a_terminal(every_check, capsys, monkeypatch, tmp_path):
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    build_window_table.main(["--domain", str(DOMAIN), "--derive-from", str(AIR_CARGO / "p02.pddl"),
                             "--out", str(tmp_path / "t.json"), "--tasks", "3", "--jobs", "1"])
    assert "build-window-table: 100%" in terminal.getvalue() and "3/3" in terminal.getvalue()
    assert progress_log.PREFIX not in capsys.readouterr().out
