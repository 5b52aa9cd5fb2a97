"""Entry point of ./fast-downward.py: FD's driver, with the translate step swapped when attacking."""

from __future__ import annotations

import argparse
import sys

from adversarial_translate import fd_install, version
from adversarial_translate.errors import AdversaryError, UsageError, exit_on, signal_exit_code

from . import arguments, online_search, run_lock, stopping, translate_step

PREFIX = "adversary"
# The lock on the SAS file this run holds (at most one), released when the run ends.
_HELD: list[run_lock.RunLock] = []


def _require_translate(parse_args):
    """Wrap FD's parse_args: an attack happens in the translate step, so it must run; and it
    owns its SAS file for the whole run (another run in the same directory is refused)."""
    def parse() -> object:
        args = parse_args()
        components = getattr(args, "components", None)
        if components is not None and "translate" not in components:
            exit_on(UsageError("--adversary needs the translate component (PDDL input, not a SAS file)"), PREFIX)
        lock = run_lock.lock_for(args.sas_file) if components is not None else None
        if lock is not None:
            try:
                lock.acquire()
            except AdversaryError as error:
                exit_on(error, PREFIX)
            _HELD.append(lock)
        return args
    return parse


def main(argv: list[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if "-h" in argv or "--help" in argv:
            print(arguments.method_help())
        if "--version" in argv or "-v" in argv:
            print(f"adversarial-downward {version()} (Fast Downward {fd_install.fd_version()})")
            sys.exit(0)
        fd_argv, options = arguments.split_adversary_args(argv)
        fd_main = fd_install.driver_module("main")
    except (AdversaryError, fd_install.FastDownwardNotFound) as error:
        exit_on(error, PREFIX)
    if options is not None:
        # FD's own option errors: one line and its driver input error code, like ours (plain FD: untouched)
        argparse.ArgumentParser.error = lambda parser, message: exit_on(UsageError(message), f"{parser.prog}: error")
        run_components = fd_install.driver_module("run_components")
        run_components.run_translate = translate_step.make_run_translate(options)
        if options.online:
            run_components.run_search = online_search.make_run_search(options)
        fd_arguments = fd_install.driver_module("arguments")
        fd_arguments.parse_args = _require_translate(fd_arguments.parse_args)
        fd_main.arguments = fd_arguments
        stopping.install()
    sys.argv = [sys.argv[0], *fd_argv]
    try:
        fd_main.main()
    except stopping.Interrupted as stop:
        sys.stdout.flush()
        print(f"{PREFIX}: stopped by {stop}", file=sys.stderr)
        sys.exit(signal_exit_code(stop.signum))
    finally:
        while _HELD:
            _HELD.pop().release()
