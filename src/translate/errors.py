"""Errors and exit codes in one place, for every entry point (driver, translator, our commands).

The codes are Fast Downward's, read from its driver's own `returncodes` module (installed with
`up-fast-downward`), never re-typed. Each kind of error we raise names the code it ends with;
`exit_on` turns one into a single line on stderr and that exit code, so no entry point writes a
traceback or a number of its own.
"""

from __future__ import annotations

import argparse
import signal
import sys
from functools import lru_cache
from types import ModuleType
from typing import Callable, NoReturn, TypeVar

from . import fd_install

T = TypeVar("T")

# FD's DRIVER_CRITICAL_ERROR, the one code that cannot be read from FD when FD itself is missing.
_FD_MISSING_CODE = 35
# FD's driver has no exit code for a run stopped by a signal; we use the shell's, 128 + its number.
_SIGNAL_CODE_BASE = 128


def signal_exit_code(signum: int) -> int:
    """The exit code of a run stopped by signal `signum` (SIGINT 130, SIGTERM 143)."""
    return _SIGNAL_CODE_BASE + int(signum)


INTERRUPTED = signal_exit_code(signal.SIGINT)


@lru_cache(maxsize=1)
def returncodes() -> ModuleType:
    """FD's `driver/returncodes.py` (SUCCESS, SEARCH_UNSOLVABLE, DRIVER_INPUT_ERROR, ...)."""
    return fd_install.driver_module("returncodes")


def code(name: str) -> int:
    """One of FD's exit codes by its name in `returncodes`, e.g. code("TRANSLATE_INPUT_ERROR")."""
    return int(getattr(returncodes(), name))


class AdversaryError(Exception):
    """An error reported as one line and one of FD's exit codes (named by `exit_code_name`)."""

    exit_code_name = "DRIVER_CRITICAL_ERROR"
    prefix = "adversary"  # how the translator entry starts the line (FD's input errors: "Error")

    @property
    def exit_code(self) -> int:
        return code(self.exit_code_name)


class UsageError(AdversaryError, ValueError):
    """Bad command-line options of one of our commands: FD's driver input error."""

    exit_code_name = "DRIVER_INPUT_ERROR"


class SpecError(UsageError):
    """A malformed `--adversary` SPEC (unknown key or method, bad value)."""


class TableError(UsageError):
    """A window table that cannot be used: unreadable, corrupt, old schema or another domain."""


class TranslateError(AdversaryError, ValueError):
    """PDDL input that cannot be read, parsed or translated: FD's translator input error."""

    exit_code_name = "TRANSLATE_INPUT_ERROR"
    prefix = "Error"


class DomainError(TranslateError):
    """A domain file that cannot be read or parsed (for window tables' domain hashes)."""


class OutputError(AdversaryError, OSError):
    """An output file (output.sas, the report, a table) that cannot be written."""

    exit_code_name = "TRANSLATE_INPUT_ERROR"
    prefix = "Error"


class UnsupportedTask(AdversaryError, ValueError):
    """A task feature a method cannot handle soundly: FD's "unsupported" code."""

    exit_code_name = "SEARCH_UNSUPPORTED"


class OracleError(AdversaryError, RuntimeError):
    """FD's search failed on a modified task (crash, input error): the attack cannot go on honestly."""

    exit_code_name = "SEARCH_CRITICAL_ERROR"


def exit_code_of(error: BaseException) -> int:
    """The exit code an error ends a run with (FD missing: its driver critical error)."""
    if isinstance(error, fd_install.FastDownwardNotFound):
        return _FD_MISSING_CODE
    if isinstance(error, AdversaryError):
        try:
            return error.exit_code
        except fd_install.FastDownwardNotFound:
            return _FD_MISSING_CODE
    if isinstance(error, MemoryError):
        return code("TRANSLATE_OUT_OF_MEMORY")
    return code("DRIVER_CRITICAL_ERROR")


def exit_on(error: BaseException, prefix: str) -> NoReturn:
    """Print `prefix: message` on one line of stderr and exit with the error's code."""
    message = " ".join(str(error).split()) or type(error).__name__
    print(f"{prefix}: {message}", file=sys.stderr)
    sys.stdout.flush()
    sys.exit(exit_code_of(error))


def option_type(parse: Callable[[str], T]) -> Callable[[str], T]:
    """An argparse `type=` from one of the SPEC validators, keeping its message (argparse drops a
    ValueError's text and prints only "invalid <name> value")."""
    def checked(text: str) -> T:
        try:
            return parse(text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(f"{error}") from None
    checked.__name__ = parse.__name__
    return checked


class ArgumentParser(argparse.ArgumentParser):
    """argparse whose errors are one line and FD's driver input error code, like FD's driver."""

    def error(self, message: str) -> NoReturn:
        exit_on(UsageError(message), f"{self.prog}: error")
