"""The planning agent: FD's search binary with the user's search options, from any state of the world.

Its calls go through an oracle of its own, so the agent's search time and the adversary's are
counted apart, and the agent never profits from the adversary's cache.
"""

from __future__ import annotations

from typing import AbstractSet

from fast_downward.translate.sas_tasks import SASTask

from ...errors import UsageError
from ..core.budget import Budget
from ..oracle.fd_search import Oracle, PlanResult
from ..oracle.planner_config import PlannerConfig, is_optimal
from .world import State

AGENT = "agent"


def agent_config(agent_search: list[str]) -> PlannerConfig:
    """The user's search options as a planner (a portfolio or no search cannot be executed step by step)."""
    if "--search" not in agent_search:
        raise UsageError("mode=online needs the agent's search options (--search ... or a --alias that is "
                         "not a portfolio)")
    args = tuple(agent_search)
    return PlannerConfig(AGENT, args, optimal=is_optimal(args))


class Agent:
    def __init__(self, task: SASTask, config: PlannerConfig, budget: Budget, time_cap: float | None) -> None:
        self.config = config
        self.oracle = Oracle(task, config, budget, jobs=1, call_time_cap=time_cap)

    def plan(self, state: State, removed: AbstractSet[int]) -> PlanResult:
        return self.oracle.solve(frozenset(removed), initial=state)

    @property
    def seconds(self) -> float:
        return self.oracle.stats.seconds

    def close(self) -> None:
        self.oracle.close()
