"""select=auto on a plain task: select=rank's removals checked by one re-plan of the predicted plan.

select=rank calls no planner: its removals raise h^FF, which the agent need not notice. Against the
paper's agent with cut=none, k <= 4, rank left hiking ptesting-2-2-3 and 2-4-3 at their unattacked cost
and lowered 2-2-4 (27 -> 23), where select=damage makes all three unsolvable at k=2; on barman rank raised
every task at every k, by more than damage (k=1: +16.7 against +5.8, 6 tasks). So rank goes first, and
the prediction (window_prediction: the agent's own search where it is satisficing and answers fast, else
the optimal race) plans with and without its removals; where the attacked plan costs no more, select=damage
attacks instead. An optimal plan that avoids the removals answers the second question without a call.
The check has CHECK_S seconds, so that rank stays fast where the prediction is slow; damage then has
the attack's budget (it plans the unattacked task again, in that time a small cost).
"""

from __future__ import annotations

from dataclasses import replace

from ..core.budget import Budget
from ..core.method import AttackContext, AttackResult
from ..oracle.fd_search import PlanResult
from ..oracle.planner_config import PlannerConfig
from ..oracle.session import PlanningSession
from ..windows.table import WindowTable
from ..windows.task_view import TaskView
from .window_damage import DEFAULT_VERIFY, damage_ranked
from .window_prediction import prediction_session

# Seconds each of the check's plans may take (a call's wall-clock cap, with FD's 0.5 s of grace and RLIMIT_CPU's
# whole seconds: about 1 s where it runs out); where the prediction is slower, rank stays unchecked. Without an
# agent search, barman's and floortile's optimal races took 4-57 s with damage after them, where rank takes
# 0.1-0.6 s; with this cap, 1.1-1.8 s.
CHECK_S = 0.5


def rank_fell_short(context: AttackContext, result: AttackResult) -> bool:
    """Whether rank's removals left the predicted plan's cost as it was (select=damage should attack
    instead), each plan asked within CHECK_S seconds; the figures go to `result.extra["rank_check"]`."""
    if not result.removals or result.attacked_unsolvable or context.budget.expired():
        return False
    remaining = context.budget.remaining()
    check_budget = Budget(CHECK_S if remaining is None else min(CHECK_S, remaining))  # also the agent's first plan
    session = prediction_session(replace(context, budget=check_budget))
    planner = session.oracle.planner
    planner = planner.portfolio[0] if planner.portfolio else planner  # of the optimal race, lmcut alone
    try:
        base = _plan(session, frozenset(), planner)
        removed = frozenset(result.indices)
        calls = session.oracle.stats.calls
        if base.solved and planner.optimal and not removed & set(base.plan):
            after = base  # an optimal plan that avoids the removals stays optimal: the cost did not rise
        else:
            after = _plan(session, removed, planner) if base.solved else None
        result.extra["rank_check"] = {"planner": planner.name, "base": _shown(base),
                                      "attacked": _shown(after) if after is not None else "not planned",
                                      "planned_attacked": session.oracle.stats.calls > calls}
    finally:
        session.close()
    if result.base_cost is None:
        result.base_cost = base.cost
    if after is not None and after.solved and base.cost is not None and after.cost <= base.cost:
        context.log(f"Adversary window (rank): the predicted plan costs {after.cost:g} after its removals, "
                    f"{base.cost:g} before; select=damage instead")
        return True
    return False


def damage_instead(context: AttackContext, table: WindowTable, view: TaskView, rank: AttackResult) -> AttackResult:
    """select=damage's attack in place of `rank`'s result, whose notes and search figures it keeps (not
    its fill's)."""
    instead = AttackResult(notes=rank.notes + ["select=auto: select=rank's removals did not raise the predicted "
                                               "plan's cost; select=damage attacked instead"],
                           extra={**{key: value for key, value in rank.extra.items() if key != "fill"},
                                  "select": "damage"})
    damage_ranked(context, table, view, instead, context.spec.options.get("verify", DEFAULT_VERIFY))
    instead.extra["matches"] = instead.extra["damage"]["table_ranked"]
    return instead


def _plan(session: PlanningSession, removed: frozenset[int], planner: PlannerConfig) -> PlanResult:
    """One plan within CHECK_S seconds (a race of searches or the fallback would take longer)."""
    return session.oracle.solve(removed, time_limit=CHECK_S, cpu_limit=CHECK_S, planner=planner)


def _shown(answer: PlanResult) -> float | str:
    """A plan's cost, else the planner's status (unsolvable, timeout, ...)."""
    return answer.cost if answer.solved and answer.cost is not None else answer.status
