"""Report step: attributes that need the unattacked (k=0) run of the same agent and task.

Adds to every run of the evaluation directory's ``properties``:
  ``base_solved`` (the k=0 run of this agent and task solved it), ``base_cost``,
  ``cost_increase`` (cost - base cost; solved attacked runs of solved tasks only),
  ``adv_success`` (base solved and the attack raised the cost or made the task proved unsolvable),
  ``adv_made_unsolvable`` (base solved and the attacked run proved unsolvable).
"""

from __future__ import annotations

import logging
from pathlib import Path

from lab import tools


def task_key(run: dict) -> tuple[str, str, str]:
    return run.get("agent", ""), run["domain"], run["problem"]


def derive_runs(runs: dict[str, dict]) -> int:
    """Add the derived attributes in place; returns the number of attacked runs without a k=0 run."""
    baselines = {task_key(r): r for r in runs.values() if r.get("adv_k") == 0}
    orphans = 0
    for run in runs.values():
        base = baselines.get(task_key(run))
        if base is None:
            orphans += 1
            continue
        base_solved = base.get("adv_outcome") == "solved" and base.get("cost") is not None
        run["base_solved"] = int(base_solved)
        if base_solved:
            run["base_cost"] = base["cost"]
        if run.get("adv_k") == 0 or not base_solved:
            continue
        solved = run.get("adv_outcome") == "solved" and run.get("cost") is not None
        if solved:
            run["cost_increase"] = run["cost"] - base["cost"]
        elif "cost_increase" in run:
            del run["cost_increase"]
        unsolvable = run.get("adv_outcome") == "unsolvable"
        run["adv_made_unsolvable"] = int(unsolvable)
        run["adv_success"] = int(unsolvable or (solved and run["cost"] > base["cost"]))
    return orphans


def add_derived(eval_dir: str) -> None:
    """The lab step: read ``eval_dir/properties``, derive, write it back."""
    props = tools.Properties(filename=Path(eval_dir) / "properties")
    if not props:
        logging.critical(f"No properties in {eval_dir}: run the fetch step first")
    orphans = derive_runs(props)
    if orphans:
        logging.warning(f"{orphans} runs have no k=0 run of the same agent and task")
    props.write()
    logging.info(f"Derived cost_increase and adv_success for {len(props)} runs")
