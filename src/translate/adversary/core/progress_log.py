"""A throttle for progress lines in the planner log, shared by every long-running attack step.

Long attacks (exact, min-unsolvable, bruteforce, building a window table) report their figures
in one line every few seconds, like FD's search log, so a log shows that they are alive and how
far they got. The first line comes only after one interval, so quick attacks print nothing
extra. Lines are checked for between units of work (planner calls, tasks): one planner call
longer than the interval delays the next line until it returns.
"""

from __future__ import annotations

import time
from typing import Callable

INTERVAL_S = 5.0  # default seconds between lines; read at construction, so tests can set it to 0
PREFIX = "Adversary progress: "


class ProgressLog:
    """Writes `PREFIX + message + elapsed` to `log` at most once per interval (never if `log` is None).

    With a None log, code that may run without one (library calls) needs no checks of its own."""

    def __init__(self, log: Callable[[str], None] | None, interval_s: float | None = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.log = log
        self.interval_s = INTERVAL_S if interval_s is None else interval_s
        self.clock = clock
        self.start = clock()
        self._due = self.start + self.interval_s
        self.lines = 0

    def maybe(self, message: Callable[[], str]) -> bool:
        """Log `message()` if the interval has passed since the last line (or the start).

        The message is a function so that its figures are only formatted when a line is due."""
        if self.log is None:
            return False
        now = self.clock()
        if now < self._due:
            return False
        self._due = now + self.interval_s
        self.lines += 1
        self.log(f"{PREFIX}{message()}, {now - self.start:.1f}s")
        return True

