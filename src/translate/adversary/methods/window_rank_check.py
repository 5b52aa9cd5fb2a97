"""select=auto on a plain task: select=rank's removals checked by one re-plan of the predicted plan.

select=rank calls no planner: its removals raise h^FF, which the agent need not notice. Against the
paper's agent with cut=none, k <= 4, rank left hiking ptesting-2-2-3 and 2-4-3 at their unattacked cost
and lowered 2-2-4 (27 -> 23), where select=damage makes all three unsolvable at k=2; on barman rank raised
every task at every k, by more than damage (k=1: +16.7 against +5.8, 6 tasks). So rank goes first, and
the prediction (window_prediction: the agent's own search where it is satisficing and answers fast, else
the optimal race) plans with and without its removals; where the attacked plan costs no more, select=damage
attacks instead, on the same prediction session.
"""

from __future__ import annotations

from ..core.method import AttackContext, AttackResult
from ..oracle.fd_search import PlanResult
from ..oracle.session import PlanningSession
from ..windows.table import WindowTable
from ..windows.task_view import TaskView
from .window_damage import DEFAULT_VERIFY, damage_ranked
from .window_prediction import prediction_session


def rank_fell_short(context: AttackContext, result: AttackResult) -> PlanningSession | None:
    """The prediction session when rank's removals did not raise the predicted plan's cost (for
    select=damage to go on with), else None; the check's figures go to `result.extra["rank_check"]`."""
    if not result.removals or result.attacked_unsolvable or context.budget.expired():
        return None
    session = prediction_session(context)
    base = session.plan()
    after = session.plan(frozenset(result.indices)) if base.solved else None
    if result.base_cost is None:
        result.base_cost = base.cost
    result.extra["rank_check"] = {"planner": session.oracle.planner.name, "base": _shown(base),
                                  "attacked": _shown(after) if after is not None else "not planned"}
    if after is not None and after.solved and base.cost is not None and after.cost <= base.cost:
        context.log(f"Adversary window (rank): the predicted plan costs {after.cost:g} after its removals, "
                    f"{base.cost:g} before; select=damage instead")
        return session
    session.close()
    return None


def damage_instead(context: AttackContext, table: WindowTable, view: TaskView, rank: AttackResult,
                   session: PlanningSession) -> AttackResult:
    """select=damage's attack on the prediction `session` (closed after), in place of `rank`'s result,
    whose notes and search figures it keeps (not its fill's)."""
    instead = AttackResult(notes=rank.notes + ["select=auto: select=rank's removals did not raise the predicted "
                                               "plan's cost; select=damage attacked instead"],
                           extra={**{key: value for key, value in rank.extra.items() if key != "fill"},
                                  "select": "damage"})
    damage_ranked(context, table, view, instead, context.spec.options.get("verify", DEFAULT_VERIFY), session)
    instead.extra["matches"] = instead.extra["damage"]["table_ranked"]
    return instead


def _shown(answer: PlanResult) -> float | str:
    """A plan's cost, else the planner's status (unsolvable, timeout, ...)."""
    return answer.cost if answer.solved and answer.cost is not None else answer.status
