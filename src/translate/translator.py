"""The translator entry: translate once with FD's translator API, attack the SAS task, write output.sas.

Run by our driver in place of `python -m fast_downward.translate`, under the same time and
memory limits. The stages and their log lines follow FD's translator, with the attack
inserted between grounding and writing. SIGINT or SIGTERM (the driver forwards its own) ends the
oracle's planner calls, removes the temporary files and exits without writing an output.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import signal
import sys
from pathlib import Path
from typing import NoReturn

from fast_downward.translate import options, timers

from .adversary import attack
from .adversary.core.budget import Budget
from .adversary.core.domain import domain_info
from .adversary.core.attack_report import log_lines, report_text
from .adversary.oracle import fd_search
from .export.attacked_pddl import attacked_pddl_files
from .errors import AdversaryError, OutputError, TranslateError, code, exit_code_of, signal_exit_code
from .files import discard_temporaries, write_all_atomically
from .gc_tuning import collect_less_often
from .translation import translate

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
    parser.add_argument("--adversary-pddl", type=Path, default=None, metavar="DIR",
                        help="also write the attacked task as DIR/domain.pddl and DIR/problem.pddl")
    parser.add_argument("--adversary-plan-file", type=Path, default=Path("sas_plan"), metavar="FILE",
                        help="mode=online: where the executed plan goes (FD's plan file)")
    parser.add_argument("--agent-time-limit", type=float, default=None, metavar="SECONDS",
                        help="mode=online: seconds per agent search (FD's --search-time-limit)")
    return parser.parse_args(argv[:split]), argv[split + 1:]


def _fail(message: str, exit_code: int) -> NoReturn:
    """End the translator process at once (the oracle's worker threads are not waited for)."""
    print(message, file=sys.stderr)
    sys.stdout.flush()
    os._exit(exit_code)


def _end_now(line: str, exit_code: int) -> NoReturn:
    """From a signal handler: end the planner calls, remove temporary files and directories, say
    one line, exit. os.write, not print: the handler may have interrupted a print."""
    fd_search.stop_all_calls()
    discard_temporaries()
    with contextlib.suppress(Exception):
        sys.stdout.flush()
    os.write(sys.stdout.fileno(), f"\n{line}\n".encode())
    os._exit(exit_code)


def _on_time_limit(signum, frame) -> None:
    _end_now("Translator hit the time limit", code("TRANSLATE_OUT_OF_TIME"))


def _on_stop(signum, frame) -> None:
    """SIGINT, SIGTERM or SIGHUP: stop without writing anything, so the previous outputs stay."""
    _end_now(f"Translator stopped by {signal.Signals(signum).name}", signal_exit_code(signum))


def _budget(spec_limit: float | None, translate_limit: float | None) -> Budget:
    limit = spec_limit
    if translate_limit is not None:
        limit = min(filter(None, [limit, translate_limit]))
    return Budget(limit, reserve_s=min(WRITE_RESERVE_MAX_S, WRITE_RESERVE_SHARE * (limit or 0)))


def run(args: argparse.Namespace, translator_argv: list[str]) -> None:
    """Translate, attack, write output.sas and the report; raises AdversaryError on bad input."""
    spec = attack.parse(args.adversary)
    said = io.StringIO()
    try:
        with contextlib.redirect_stderr(said):
            options.set_options(translator_argv)
    except SystemExit as error:
        if not error.code:  # --help: argparse printed it
            sys.stdout.flush()
            os._exit(0)
        last = [line for line in said.getvalue().splitlines() if line.strip()][-1:]
        raise TranslateError(f"bad translator options: {last[0] if last else error.code}") from None
    timer = timers.Timer()
    sas_task = translate(options.options.domain, options.options.problem, quiet=False, set_options=False)
    budget = _budget(spec.time_limit, args.adversary_time_limit)
    if spec.method == attack.ONLINE:
        return _run_online(args, spec, sas_task, budget, timer)
    with timers.timing("Attacking task", block=True):
        report = attack.attack(sas_task, spec, budget, log=lambda line: print(line, flush=True),
                               agent_search=json.loads(args.agent_search),
                               domain=domain_info(options.options.domain),
                               pddl=(options.options.domain, options.options.problem))
    for line in log_lines(report):
        print(line)
    outputs = {}
    if args.adversary_pddl is not None:
        with timers.timing("Writing the attacked task as PDDL"):
            outputs = attacked_pddl_files(args.adversary_pddl, report, [op.name for op in sas_task.operators],
                                          options.options.domain, options.options.problem, spec.get("pddl"))
    _write_outputs(args, sas_task, report, outputs, timer)


def _write_outputs(args: argparse.Namespace, sas_task, report: dict, outputs: dict, timer) -> None:
    """output.sas, the report and `outputs`, all or none: a report that cannot be written leaves the
    previous output.sas."""
    with timers.timing("Writing output"):
        text = io.StringIO()
        sas_task.output(text)
        try:
            write_all_atomically({Path(options.options.sas_file): text.getvalue(),
                                  args.adversary_report: report_text(report), **outputs})
        except (OSError, ValueError) as error:
            raise OutputError(f"cannot write output: {error}") from None
    print(f"Adversary report: {args.adversary_report}")
    print("Done! %s" % timer)
    sys.stdout.flush()


def _run_online(args: argparse.Namespace, spec, sas_task, budget: Budget, timer) -> None:
    """mode=online: execute the agent against the adversary; write output.sas (the world the run ended
    in: the task minus what was removed, from the agent's last state, so FD's search on it answers as
    the agent's last search did), the report and, when the agent reached the goal, the executed plan;
    all or none."""
    from .adversary.online import loop, report as online_report

    with timers.timing("Executing the agent's plans against the online adversary", block=True):
        run_ = loop.run_online(sas_task, spec, budget, json.loads(args.agent_search), args.agent_time_limit,
                               log=lambda line: print(line, flush=True),
                               pddl=(options.options.domain, options.options.problem),
                               domain=domain_info(options.options.domain))
    names = [op.name for op in sas_task.operators]  # a Stackelberg task is now its follower's task
    report = online_report.build_online_report(spec, run_, names)
    for line in online_report.log_lines(report):
        print(line)
    attack.remove_operators(sas_task, sorted(run_.model.operators_of(run_.removed_units)))
    sas_task.init.values = list(run_.final_state)
    plan = {args.adversary_plan_file: online_report.plan_text(run_, names)} if run_.ending == loop.GOAL else {}
    _write_outputs(args, sas_task, report, plan, timer)
    _remove_old_plans(args.adversary_plan_file, keep=bool(plan))


def _remove_old_plans(plan_file: Path, keep: bool) -> None:
    """FD's search removes older plan files when it starts; the online run does once its outputs are
    written (a run that fails touches nothing): the numbered ones, and the plain one unless it is new."""
    for old in plan_file.parent.glob(plan_file.name + ".*"):
        if old.suffix[1:].isdigit():
            old.unlink(missing_ok=True)
    if not keep:
        plan_file.unlink(missing_ok=True)


def main(argv: list[str] | None = None) -> None:
    args, translator_argv = parse_args(sys.argv[1:] if argv is None else argv)
    collect_less_often()
    signal.signal(signal.SIGXCPU, _on_time_limit)
    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, _on_stop)
    try:
        run(args, translator_argv)
    except MemoryError:
        _fail("Translator ran out of memory", exit_code_of(MemoryError()))
    except AdversaryError as error:
        _fail(f"{error.prefix}: {error}", exit_code_of(error))
