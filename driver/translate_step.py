"""Our translate component: FD's limits and process handling, our translator hook.

FD's driver calls `run_components.run_translate(args)`; with `--adversary` we substitute this
function, which runs `python -m adversarial_translate` under the translate time and memory
limits that FD computes, so the attack's time counts toward `--overall-time-limit`.
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path
from typing import Callable

from adversarial_translate import fd_install
from adversarial_translate.errors import code

from .arguments import AdversaryOptions


def report_path(options: AdversaryOptions, plan_file: Path) -> Path:
    return options.report if options.report is not None else Path(plan_file).parent / "adversary.json"


def make_run_translate(options: AdversaryOptions) -> Callable:
    call = fd_install.driver_module("call")
    limits = fd_install.driver_module("limits")

    def run_translate(args) -> tuple[int, bool]:
        logging.info("Running translator with adversary.")
        report = report_path(options, args.plan_file)
        if not report.parent.is_dir():
            print(f"adversary: the directory of the report {report} does not exist", file=sys.stderr)
            return code("DRIVER_INPUT_ERROR"), False
        time_limit = limits.get_time_limit(args.translate_time_limit, args.overall_time_limit)
        memory_limit = limits.get_memory_limit(args.translate_memory_limit, args.overall_memory_limit)
        cmd = [sys.executable, "-m", "adversarial_translate",
               "--adversary", options.spec.text,
               "--adversary-report", str(report),
               "--agent-search", json.dumps(list(args.search_options or []))]
        if time_limit is not None:
            cmd += ["--adversary-time-limit", str(time_limit)]
        cmd += ["--", *map(str, args.translate_inputs), *map(str, args.translate_options)]
        stderr, returncode = call.get_error_output_and_returncode(
            "translator", cmd, time_limit=time_limit, memory_limit=memory_limit)
        if stderr:
            sys.stderr.write(stderr.decode(errors="replace"))
            sys.stderr.flush()
        if returncode == 0:
            return 0, True
        if returncode == 1:
            return code("TRANSLATE_CRITICAL_ERROR"), False
        return returncode, False

    return run_translate
