"""The adversary's time budget, counted the way FD's driver counts it.

FD's `--overall-time-limit` charges CPU time of the driver and all children (os.times);
the adversary runs inside the translate step, so its own and its planner calls' time is
charged there. We stop when either wall-clock or CPU time used reaches the limit.
"""

from __future__ import annotations

import contextlib
import os
import time
from typing import Callable, Iterator


# Below this many seconds left, no planner call is worth starting.
MIN_CALL_S = 0.05


class Budget:
    def __init__(self, limit_s: float | None, reserve_s: float = 0.0) -> None:
        self.limit_s = limit_s
        self.reserve_s = reserve_s
        # CPU seconds of children still running that os.times does not count until they are reaped
        # (the symbolic servers, up for a whole attack)
        self.cpu_sources: list[Callable[[], float]] = []
        self._wall_start = time.monotonic()
        self._cpu_start = self._cpu()
        self.exhausted = False

    def _cpu(self) -> float:
        times = os.times()
        return (times.user + times.system + times.children_user + times.children_system
                + sum(source() for source in self.cpu_sources))

    def elapsed(self) -> float:
        wall = time.monotonic() - self._wall_start
        return max(wall, self._cpu() - self._cpu_start)

    def wall_elapsed(self) -> float:
        return time.monotonic() - self._wall_start

    def remaining(self) -> float | None:
        """Seconds left, or None when unlimited."""
        if self.limit_s is None:
            return None
        return max(0.0, self.limit_s - self.reserve_s - self.elapsed())

    def expired(self) -> bool:
        remaining = self.remaining()
        if remaining is not None and remaining <= MIN_CALL_S:
            self.exhausted = True
        return self.exhausted

    def call_limit(self, cap: float | None) -> float | None:
        """Time limit for one planner call: the cap, never beyond what is left."""
        remaining = self.remaining()
        if remaining is None:
            return cap
        return remaining if cap is None else min(cap, remaining)

    @contextlib.contextmanager
    def holding_back(self, seconds: float) -> Iterator[None]:
        """Within the block, `seconds` more of the budget are kept back, for the work that follows it."""
        self.reserve_s += seconds
        try:
            yield
        finally:
            self.reserve_s -= seconds
