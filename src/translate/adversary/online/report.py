"""The online run's outputs: the report (the attack report's keys plus `online`), the executed plan
file in FD's format, and the log lines lab's parsers read."""

from __future__ import annotations

import math
from typing import Any

from ...errors import code
from ..core.attack_report import LOG_PREFIX, build_report
from ..core.method import AttackResult, unit_removals
from ..core.spec import AdversarySpec
from .loop import EXIT_CODE_NAMES, GOAL, OnlineRun


def exit_code(run: OnlineRun) -> int:
    """FD's exit code for how the run ended (the agent gave up in a state: its search's code)."""
    return code(EXIT_CODE_NAMES[run.ending])


def _finite(value: float) -> float | None:
    """JSON has no infinity: a removal predicted to leave the agent no plan has no predicted cost."""
    return None if math.isinf(value) else value


def build_online_report(spec: AdversarySpec, run: OnlineRun, operator_names: list[str]) -> dict[str, Any]:
    model = run.model
    removals, seen = [], set()
    for intervention in run.interventions:
        removals += unit_removals(model, operator_names, intervention.units, f"online, before step {intervention.step}",
                                  seen, predicted_cost=_finite(intervention.predicted_cost),
                                  makes_unsolvable=math.isinf(intervention.predicted_cost))
    result = AttackResult(removals=removals, timed_out=run.ending == "out-of-time",
                          attacked_unsolvable=run.ending == "unsolvable", base_cost=run.base_cost,
                          notes=[*model.notes, *run.notes])
    removed = {r.index for r in removals}
    reached = run.ending == GOAL
    executed = run.executed_cost if reached else None
    steps = max(1, len(run.trajectory))
    online = {
        "threat": spec.get("threat"), "ending": run.ending, "reached_goal": reached, "exit_code": exit_code(run),
        "executed_cost": executed, "executed_length": len(run.trajectory), "base_cost": run.base_cost,
        "cost_increase": None if executed is None or run.base_cost is None else executed - run.base_cost,
        "attack_succeeded": run.base_cost is not None and (not reached or executed > run.base_cost),
        "replans": len(run.replans) - 1 if run.replans else 0,
        "interventions": [{"step": i.step, "units": [model.units[u].name for u in i.units],
                           "operators": sorted(operator_names[op] for op in model.operators_of(i.units)),
                           "cost": model.cost_of(i.units), "predicted_executed_cost": _finite(i.predicted_cost),
                           "predicted_unsolvable": math.isinf(i.predicted_cost),
                           "replan": i.replan.as_json() if i.replan else None} for i in run.interventions],
        "agent_plans": [replan.as_json() for replan in run.replans],
        "trajectory": [operator_names[op] for op in run.trajectory],
        "agent_seconds": round(run.agent_seconds, 4), "adversary_seconds": round(run.adversary_seconds, 4),
        "adversary_seconds_per_step": round(run.adversary_seconds / steps, 5),
        "adversary_evaluations": run.evaluations, "relaxed_dead_ends": run.relaxed_dead_ends,
        "prediction_hits": run.prediction_hits, "prediction_misses": run.prediction_misses,
        "strategy": spec.get("strategy"),
        **({"table": run.table_source, "table_matches": run.table_matches} if run.table_source else {}),
    }
    extra = {"mode": "online", "online": online, **model.report(run.removed_units, operator_names)}
    return build_report(spec, result, len(operator_names), len(operator_names) - len(removed), run.seconds, extra)


def plan_text(run: OnlineRun, operator_names: list[str]) -> str:
    """The executed trajectory as FD writes a plan: one operator per line, then its cost."""
    lines = [f"{operator_names[op]}\n" for op in run.trajectory]
    kind = "unit cost" if run.world.unit_cost else "general cost"
    return "".join(lines) + f"; cost = {run.executed_cost} ({kind})\n"


def log_lines(report: dict[str, Any]) -> list[str]:
    online = report["online"]
    lines = [f"{LOG_PREFIX} mode: online", f"{LOG_PREFIX} threat: {online['threat']}", f"{LOG_PREFIX} k: {report['k']}"]
    for position, intervention in enumerate(online["interventions"], 1):
        lines.append(f"{LOG_PREFIX} intervention {position}: before step {intervention['step']}: "
                     f"{', '.join(intervention['units'])}")
    lines += [f"{LOG_PREFIX} removed operator {position}: {name}" for position, name in enumerate(report["removed"], 1)]
    lines += [f"{LOG_PREFIX} removed operators: {len(report['removed'])}",
              f"{LOG_PREFIX} online ending: {online['ending']}",
              f"{LOG_PREFIX} online replans: {online['replans']}",
              f"{LOG_PREFIX} online base cost: {online['base_cost']}",
              f"{LOG_PREFIX} online executed cost: {online['executed_cost']}",
              f"{LOG_PREFIX} online attack succeeded: {online['attack_succeeded']}",
              f"{LOG_PREFIX} online adversary time: {online['adversary_seconds']:.3f}s",
              f"{LOG_PREFIX} online agent time: {online['agent_seconds']:.3f}s",
              f"{LOG_PREFIX} time: {report['adversary_time_s']:.3f}s"]
    return lines + [f"{LOG_PREFIX} note: {note}" for note in report["notes"]]
