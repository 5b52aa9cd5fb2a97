"""Translate PDDL to a SAS task in memory, quietly, with errors as exceptions (for table building).

The hook translates the attacked task itself; this is for the other tasks the adversary needs:
training problems given on the command line. FD's translator prints its progress to stdout and
reads global options, so both are handled here.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

from fast_downward.translate import normalize, options, pddl_parser
from fast_downward.translate.main import pddl_to_sas
from fast_downward.translate.sas_tasks import SASTask


class TranslateError(ValueError):
    """The PDDL input cannot be read, parsed or translated."""


def is_trivially_unsolvable(task: SASTask) -> bool:
    """FD's translator replaces tasks it proves unsolvable by a one-variable task with no operators."""
    return (not task.operators and len(task.variables.ranges) == 1
            and any(task.init.values[var] != value for var, value in task.goal.pairs))


def load_task(domain: str | Path, problem: str | Path) -> SASTask:
    for kind, path in (("domain", domain), ("problem", problem)):
        if not Path(path).is_file():
            raise TranslateError(f"cannot read {kind} file {path}: no such file")
    sink = io.StringIO()
    try:
        with contextlib.redirect_stdout(sink):
            options.set_options([str(domain), str(problem)])
            task = pddl_parser.open(domain_filename=str(domain), problem_filename=str(problem))
            normalize.normalize(task)
            return pddl_to_sas(task)
    except SystemExit as error:
        raise TranslateError(f"{problem}: {str(error.code).strip().splitlines()[0]}") from None
    except (pddl_parser.ParseError, AssertionError, KeyError, ValueError) as error:
        raise TranslateError(f"{problem}: cannot translate: {str(error).splitlines()[0] if str(error) else type(error).__name__}") from None
