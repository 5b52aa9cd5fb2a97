"""Progress lines: the throttle with a fake clock."""

from __future__ import annotations

import pytest

from adversarial_translate.adversary.core import progress_log
from adversarial_translate.adversary.core.progress_log import ProgressLog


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
