"""`bruteforce` under a threat model: the paper's greedy step over removal units instead of operators.

Each step re-plans without each affordable unit that breaks the current plan (in parallel) and
removes the most damaging one, the cheaper on a tie; unsolvable counts as infinitely damaging,
except with keep=solvable, where such a unit is passed over (as are units that cut the goal off
in the delete relaxation, without a planner call).
"""

from __future__ import annotations

import math

from ..core.method import AttackContext, AttackResult, removals_of_units
from ..oracle.session import PlanningSession
from ..relaxed.reachability import RelaxedTask, unsupported_features


def greedy_units(context: AttackContext, session: PlanningSession) -> AttackResult:
    model = context.model
    result = AttackResult(units=[])
    base = session.plan()
    result.base_cost = base.cost
    result.remember(base)
    relaxed = None if unsupported_features(context.task) else RelaxedTask(context.task)
    chosen: list[int] = []
    spent = calls = 0
    while True:
        if base.unsolvable:
            result.attacked_unsolvable = True
            break
        if not base.solved or not base.plan:
            result.notes.append("the adversary's planner found no plan" if not base.solved
                                else "the adversary's plan is empty (the goal holds initially); nothing to remove")
            break
        removed = model.operators_of(chosen)
        candidates = [u for u in sorted(model.units_meeting(base.plan))
                      if u not in chosen and spent + model.costs[u] <= model.budget]
        if model.keep_solvable and relaxed is not None:
            candidates = [u for u in candidates if relaxed.goal_reachable(removed | model.units[u].operators)]
        if not candidates:
            break
        answers = session.plan_many([removed | model.units[u].operators for u in candidates])
        calls += len(candidates)
        best = None
        for unit, answer in zip(candidates, answers):
            if answer.unsolvable and model.keep_solvable:
                continue
            value = math.inf if answer.unsolvable else answer.cost if answer.solved else None
            if value is not None and (best is None or (value, -model.costs[unit]) > best[0]):
                best = ((value, -model.costs[unit]), unit, answer)
        if best is None:
            break
        _, unit, base = best
        result.remember(base)
        chosen.append(unit)
        spent += model.costs[unit]
        context.log(f"Adversary bruteforce step {len(chosen)}: {model.units[unit].name} -> "
                    f"{'unsolvable' if base.unsolvable else base.cost}")
        if context.budget.expired():
            break
    result.timed_out = context.budget.expired()
    if result.attacked_unsolvable is None and base.status in ("solved", "unsolvable"):
        result.attacked_unsolvable = base.unsolvable
    result.units = chosen
    result.removals = removals_of_units(context, chosen, "most damaging unit",
                                        makes_unsolvable=bool(base.unsolvable and chosen))
    result.extra["candidates"] = {"planner_calls": calls, "skipped_by_relaxation": 0, "skipped_by_bound": 0,
                                  "unknown": 0}
    return result
