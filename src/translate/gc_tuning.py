"""How often Python's cyclic garbage collector runs, for commands that hold a large grounded task.

A translated task is millions of small objects that live to the end of the run (facts, conditions,
operators), and with Python's default thresholds the collector traverses young ones every 700
allocations. On Stackelberg nomystery-tc8 prob22 (18.5k operators) that was about a quarter of a
frontier's run: robustness-curve.py took 2.2-2.8 s, 1.7-2.1 s with the collector off, and the same
with COLLECT_EVERY (2.1 s of it translation before, 1.0-1.2 s paused). Reference counting frees
everything else as before; the collector still takes cycles, only less often, for about 1 MB more
peak memory there.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator

COLLECT_EVERY = 100_000  # allocations (less deallocations) between young collections; Python's default: 700


@contextlib.contextmanager
def cyclic_gc_paused() -> Iterator[None]:
    """The collector off for the block (FD's translator: nearly everything it allocates lives on), as it
    was after it."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def collect_less_often() -> None:
    """For a command's process: young collections every COLLECT_EVERY allocations, older ones as before."""
    _, older, oldest = gc.get_threshold()
    gc.set_threshold(COLLECT_EVERY, older, oldest)
