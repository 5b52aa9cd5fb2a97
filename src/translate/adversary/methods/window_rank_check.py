"""select=auto on a plain task: select=rank's removals checked by one re-plan of the predicted plan.

select=rank calls no planner: its removals raise h^FF, which the agent need not notice. Against the
paper's agent with cut=none, k <= 4, rank left hiking ptesting-2-2-3 and 2-4-3 at their unattacked cost
and lowered 2-2-4 (27 -> 23), where select=damage makes all three unsolvable at k=2; on barman rank raised
every task at every k, by more than damage (k=1: +16.7 against +5.8, 6 tasks). So rank goes first, and
the predicting search (the agent's own where threat=auto would ask it first, else the planner keys, else
lmcut) plans with and without its removals; where the attacked plan costs no more, select=damage attacks
instead. An optimal plan that avoids the removals answers the second question without a call.
Each plan may search CHECK_S seconds; FD's max_time stops it (a wall-clock cap of under a second costs FD's
kill grace and RLIMIT_CPU's whole seconds: about 1 s a call), and the first runs beside rank's search
(RankCheck). Damage then has the attack's budget.
"""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

from ...resources import available_cores
from ..core.budget import Budget
from ..core.method import AttackContext, AttackResult
from ..oracle import planner_config
from ..oracle.fd_search import Oracle, PlanResult
from ..oracle.planner_config import PlannerConfig, time_capped
from ..windows.table import WindowTable
from ..windows.task_view import TaskView
from .window_damage import DEFAULT_VERIFY, damage_ranked
from .window_prediction import agent_planner, agent_predicts, prediction_threat

# Search seconds for each of the check's plans (FD's max_time; check-time=). air-cargo p06's optimal plan
# (make example) takes lmcut 0.40-0.75 s, hiking's the paper's agent milliseconds. Where the plan is out of
# reach, this is what the check costs: without an agent search, barman's and floortile's lmcut plans take
# 4-57 s, and their attacks ~1.05 s where rank alone takes 0.1-0.6 s (check-time=0.1 makes that ~0.15 s).
CHECK_S = 1.0
LOAD_S = 0.5  # wall-clock seconds on top for FD to read the task before max_time starts counting


class RankCheck:
    """The check of one select=rank attack. Its first question, the unattacked task's plan, does not depend
    on rank's removals: with a second core it is asked in the background while rank searches, so that
    where the plan is out of reach (barman, floortile) the check costs what rank's own search leaves over."""

    def __init__(self, context: AttackContext) -> None:
        self.seconds = check_seconds(context)
        self.planner = check_planner(context)
        capped = time_capped(self.planner, self.seconds)
        self.limit = self.seconds + LOAD_S if capped else self.seconds
        self.oracle = Oracle(context.task, capped or self.planner, Budget(context.budget.remaining()), jobs=1)
        self._stop = threading.Event()
        self._pool = ThreadPoolExecutor(max_workers=1) if available_cores() > 1 else None
        self._base = self._pool.submit(self._plan, frozenset()) if self._pool else None

    def _plan(self, removed: frozenset[int]) -> PlanResult:
        return self.oracle.solve(removed, time_limit=self.limit, cancel=self._stop, cpu_limit=self.limit)

    def fell_short(self, context: AttackContext, result: AttackResult) -> bool:
        """Whether rank's removals left the predicted plan's cost as it was (select=damage should attack
        instead); the figures go to `result.extra["rank_check"]`."""
        if not result.removals or result.attacked_unsolvable or context.budget.expired():
            return False
        base = self._base.result() if self._base else self._plan(frozenset())
        removed = frozenset(result.indices)
        if base.solved and self.planner.optimal and not removed & set(base.plan):
            after = base  # an optimal plan that avoids the removals stays optimal: the cost did not rise
        else:
            after = self._plan(removed) if base.solved else None
        result.extra["rank_check"] = {"planner": self.planner.name, "seconds": self.seconds, "base": _shown(base),
                                      "attacked": _shown(after) if after is not None else "not planned",
                                      "planned_attacked": self.oracle.stats.calls > 1}
        if result.base_cost is None:
            result.base_cost = base.cost
        if after is not None and after.solved and base.cost is not None and after.cost <= base.cost:
            context.log(f"Adversary window (rank): the predicted plan costs {after.cost:g} after its removals, "
                        f"{base.cost:g} before; select=damage instead")
            return True
        return False

    def close(self) -> None:
        """Stop a plan still running (rank ended without removals to check) and let the task go."""
        self._stop.set()
        if self._pool:
            self._pool.shutdown(wait=True)
        self.oracle.close()


def check_seconds(context: AttackContext) -> float:
    """Search seconds for each of the check's plans: check-time= (CHECK_S), and at most a third of what is
    left (two plans, and damage after them)."""
    seconds = context.spec.options.get("check-time", CHECK_S)
    remaining = context.budget.remaining()
    return seconds if remaining is None else round(min(seconds, remaining / 3), 3)


def check_planner(context: AttackContext) -> PlannerConfig:
    """Whose plans the check predicts, as select=damage would ask first (window_prediction): the agent's own
    search, else the planner keys, else lmcut (the first of the optimal race, alone: a race would not end
    within the check's seconds)."""
    options = context.spec.options
    agent = agent_planner(context)
    if agent is not None and (agent_predicts(context) or prediction_threat(options) == "agent-heuristic"):
        return agent
    if options.get("planner") or options.get("planner-alias"):
        return planner_config.from_options(options)[0]
    return planner_config.optimal_planner(planner_config.AUTO).portfolio[0]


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


def _shown(answer: PlanResult) -> float | str:
    """A plan's cost, else the planner's status (unsolvable, timeout, ...)."""
    return answer.cost if answer.solved and answer.cost is not None else answer.status
