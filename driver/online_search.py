"""The search step of `mode=online`: the execution loop ran in the translate step (it needs the task
in memory), so this step only reads how the run ended from the report and says it in FD's words.

It prints the executed plan's length and cost as FD's search does, so lab's parsers read the executed
cost, and it ends with the code the agent's last search ended with (0 at the goal).
"""

from __future__ import annotations

import json
import logging
from typing import Callable

from adversarial_translate.errors import code

from .arguments import AdversaryOptions
from .translate_step import report_path


def make_run_search(options: AdversaryOptions) -> Callable:
    def run_search(args) -> tuple[int, bool]:
        logging.info("Running search (mode=online: the agent's searches ran in the execution loop).")
        report = report_path(options, args.plan_file)
        try:
            online = json.loads(report.read_text())["online"]
        except (OSError, ValueError, KeyError) as error:
            print(f"adversary: the online report {report} cannot be read: {error}")
            return code("SEARCH_CRITICAL_ERROR"), False
        if online["reached_goal"]:
            print("Solution found.")
            print(f"Plan length: {online['executed_length']} step(s).")
            print(f"Plan cost: {online['executed_cost']}")
        else:
            print(f"The agent did not reach the goal: {online['ending']}.")
        print(f"Executed plan: {args.plan_file}" if online["reached_goal"] else "No executed plan written.")
        exit_code = int(online["exit_code"])
        return exit_code, exit_code == 0
    return run_search
