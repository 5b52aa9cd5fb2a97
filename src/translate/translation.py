"""PDDL to a SAS task in memory with FD's translator API: the one translate stage of every command.

FD's translator reads global options and prints its progress to stdout; `translate` sets the
options for the two files unless the caller set them already (the translator entry passes FD's
own translator options), prints FD's log lines or swallows them (`quiet`), and turns every
error FD's parser and normalizer raise on odd PDDL into one TranslateError, never an exit.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

from fast_downward.translate import normalize, options, pddl_parser, timers
from fast_downward.translate.main import dump_statistics, pddl_to_sas
from fast_downward.translate.sas_tasks import SASTask

from .errors import TranslateError
from .gc_tuning import cyclic_gc_paused


def is_trivially_unsolvable(task: SASTask) -> bool:
    """FD's translator replaces tasks it proves unsolvable by a one-variable task with no operators
    and no axioms (an empty goal also gives one variable and no operators, but an axiom that
    makes the goal true)."""
    return (not task.operators and not task.axioms and len(task.variables.ranges) == 1
            and any(task.init.values[var] != value for var, value in task.goal.pairs))


def _first_line(error: BaseException) -> str:
    text = str(error).strip()
    return text.splitlines()[0] if text else type(error).__name__


def _explain(error: Exception) -> str:
    """FD's translator assumes well-formed PDDL; what its exceptions mean for the PDDL's author."""
    if isinstance(error, StopIteration):
        return "a PDDL file is empty or ends too early"
    if isinstance(error, KeyError):
        return f"undefined name {_first_line(error)} (a type, object, predicate or constant not declared)"
    if isinstance(error, (TypeError, AttributeError)):
        return f"malformed PDDL, a term or list where FD expects a name ({type(error).__name__}: {_first_line(error)})"
    return f"{type(error).__name__}: {_first_line(error)}"


def translate(domain: str | Path, problem: str | Path, quiet: bool = True,
              set_options: bool = True) -> SASTask:
    """FD's pipeline up to the SAS task (parse, normalize, pddl_to_sas), the cyclic collector paused
    (gc_tuning); raises TranslateError."""
    for kind, path in (("domain", domain), ("problem", problem)):
        if not Path(path).is_file():
            why = "is a directory" if Path(path).is_dir() else "no such file"
            raise TranslateError(f"cannot read {kind} file {path}: {why}")
    sink = io.StringIO() if quiet else None
    with contextlib.redirect_stdout(sink) if sink is not None else contextlib.nullcontext(), cyclic_gc_paused():
        try:
            if set_options:
                options.set_options([str(domain), str(problem)])
            with timers.timing("Parsing", True):
                task = pddl_parser.open(domain_filename=str(domain), problem_filename=str(problem))
            with timers.timing("Normalizing task"):
                normalize.normalize(task)
            sas_task = pddl_to_sas(task)
        except MemoryError:
            raise
        except pddl_parser.ParseError as error:
            raise TranslateError(f"cannot parse PDDL input: {_first_line(error)}") from None
        except SystemExit as error:  # FD's parser exits on some errors, with the message as code
            raise TranslateError(f"{problem}: {_first_line(Exception(error.code))}") from None
        except Exception as error:  # FD's parser, normalizer and grounder raise odd exceptions on odd PDDL
            raise TranslateError(f"cannot translate {domain} with {problem}: {_explain(error)}") from None
        if not quiet:
            dump_statistics(sas_task)
    return sas_task

