"""SIGINT, SIGTERM (and SIGHUP) during a run with --adversary: one line and an exit code, no traceback.

FD's driver lets Ctrl-C become a KeyboardInterrupt traceback and has no exit code of its own for
a stopped run, while the translator and its `downward` processes ran on. With --adversary our
driver installs `install()`'s handlers: the first signal raises `Interrupted` in the main thread.
The translate step then forwards the signal to the translator (which ends its planner calls and
exits without writing), FD's `call` kills a running search as the exception passes, and `main`
prints one line and exits with `errors.signal_exit_code` (the shell's 128 + the signal number).
"""

from __future__ import annotations

import signal

# SIGHUP too: the translator runs in its own session, so a closed terminal's hangup reaches only us.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class Interrupted(BaseException):
    """The run got SIGINT or SIGTERM (BaseException, like KeyboardInterrupt: no `except Exception` stops it)."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


_received: list[int] = []


def _raise_once(signum: int, frame) -> None:
    """The first signal stops the run; later ones are ignored so they cannot cut the clean-up short."""
    if _received:
        return
    _received.append(signum)
    raise Interrupted(signum)


def install() -> None:
    for signum in STOP_SIGNALS:
        signal.signal(signum, _raise_once)
