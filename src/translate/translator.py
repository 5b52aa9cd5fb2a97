"""The translator hook: translate once with FD's translator API, attack the SAS task, write output.sas.

Run by our driver in place of `python -m fast_downward.translate`, under the same time and
memory limits. The stages and their log lines follow FD's translator, with the attack
inserted between grounding and writing.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import signal
import sys
from pathlib import Path

from fast_downward.translate import normalize, options, pddl_parser, timers
from fast_downward.translate.main import dump_statistics, pddl_to_sas

from .adversary import attack as run
from .adversary.core.budget import Budget
from .adversary.core.domain import DomainError, read_domain
from .adversary.core.report import log_lines, write_atomically, write_report
from .adversary.methods.exact_support import UnsupportedTask
from .adversary.core.spec import SpecError

TRANSLATE_OUT_OF_MEMORY = 20
TRANSLATE_OUT_OF_TIME = 21
TRANSLATE_INPUT_ERROR = 31
SEARCH_UNSUPPORTED = 34
DRIVER_INPUT_ERROR = 36
# Share of the translate budget (at most 1 s) kept back for writing output.sas and the report.
WRITE_RESERVE_SHARE, WRITE_RESERVE_MAX_S = 0.1, 1.0


def parse_args(argv: list[str]) -> tuple[argparse.Namespace, list[str]]:
    if "--" not in argv:
        raise SystemExit("usage: python -m adversarial_translate ADVERSARY-OPTIONS -- DOMAIN PROBLEM [OPTIONS]")
    split = argv.index("--")
    parser = argparse.ArgumentParser(prog="python -m adversarial_translate")
    parser.add_argument("--adversary", required=True, metavar="SPEC")
    parser.add_argument("--adversary-report", required=True, type=Path, metavar="FILE")
    parser.add_argument("--adversary-time-limit", type=float, default=None, metavar="SECONDS")
    parser.add_argument("--agent-search", default="[]", help="the agent's search options (JSON list)")
    return parser.parse_args(argv[:split]), argv[split + 1:]


def _exit(message: str, code: int) -> None:
    print(message, file=sys.stderr)
    sys.stdout.flush()
    os._exit(code)


def _on_time_limit(signum, frame) -> None:
    print("\nTranslator hit the time limit")
    sys.stdout.flush()
    os._exit(TRANSLATE_OUT_OF_TIME)


def translate(domain: str, problem: str):
    """FD's translation pipeline up to the SAS task, in memory."""
    for kind, path in (("domain", domain), ("problem", problem)):
        if not Path(path).is_file():
            _exit(f"Error: cannot read {kind} file {path}: no such file", TRANSLATE_INPUT_ERROR)
    try:
        with timers.timing("Parsing", True):
            task = pddl_parser.open(domain_filename=domain, problem_filename=problem)
    except pddl_parser.ParseError as error:
        _exit(f"Error: cannot parse PDDL input: {error}", TRANSLATE_INPUT_ERROR)
    except SystemExit as error:
        _exit(str(error.code).strip(), TRANSLATE_INPUT_ERROR)
    with timers.timing("Normalizing task"):
        normalize.normalize(task)
    sas_task = pddl_to_sas(task)
    dump_statistics(sas_task)
    return sas_task


def _domain_info(path: str):
    """Name, constants and schema hashes of the domain, for methods that use window tables."""
    try:
        return read_domain(path)
    except DomainError:
        return None


def main(argv: list[str] | None = None) -> None:
    args, translator_argv = parse_args(sys.argv[1:] if argv is None else argv)
    signal.signal(signal.SIGXCPU, _on_time_limit)
    try:
        spec = run.parse(args.adversary)
    except SpecError as error:
        _exit(f"adversary: {error}", DRIVER_INPUT_ERROR)
    try:
        options.set_options(translator_argv)
    except SystemExit as error:
        if not error.code:  # --help: argparse printed it
            sys.stdout.flush()
            os._exit(0)
        _exit("Error: bad translator options (argparse's message is above)", TRANSLATE_INPUT_ERROR)
    timer = timers.Timer()
    budget_limit = spec.time_limit
    if args.adversary_time_limit is not None:
        budget_limit = min(filter(None, [budget_limit, args.adversary_time_limit]))
    try:
        sas_task = translate(options.options.domain, options.options.problem)
        budget = Budget(budget_limit, reserve_s=min(WRITE_RESERVE_MAX_S, WRITE_RESERVE_SHARE * (budget_limit or 0)))
        with timers.timing("Attacking task", block=True):
            report = run.attack(sas_task, spec, budget, log=lambda line: print(line, flush=True),
                                agent_search=json.loads(args.agent_search),
                                domain=_domain_info(options.options.domain))
        for line in log_lines(report):
            print(line)
        with timers.timing("Writing output"):
            text = io.StringIO()
            sas_task.output(text)
            write_atomically(Path(options.options.sas_file), text.getvalue())
            write_report(args.adversary_report, report)
    except SpecError as error:
        _exit(f"adversary: {error}", DRIVER_INPUT_ERROR)
    except UnsupportedTask as error:
        _exit(f"adversary: {error}", SEARCH_UNSUPPORTED)
    except MemoryError:
        _exit("Translator ran out of memory", TRANSLATE_OUT_OF_MEMORY)
    except OSError as error:
        _exit(f"Error: cannot write output: {error}", TRANSLATE_INPUT_ERROR)
    print(f"Adversary report: {args.adversary_report}")
    print("Done! %s" % timer)
    sys.stdout.flush()
