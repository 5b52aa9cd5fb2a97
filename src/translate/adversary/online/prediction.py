"""Threat models: what the online adversary knows of the agent, and so how it predicts the agent's plan.

* informed        - is told the agent's current plan.
* agent-heuristic - knows the agent's search and heuristic (its FD options): it runs that search
                    itself from the agent's state, so it predicts the plan the agent will follow.
* blackbox        - knows only the states and the operators applied: it predicts with its own
                    planner (`planner=` or `planner-alias=`; default lama-first, since it is asked
                    for a plan at every step the agent leaves its guess, and an optimal planner's
                    seconds per call would be spent many times over).
The same knowledge tells it how the agent answers a removal: informed and agent-heuristic simulate the
agent's own search, blackbox its own planner. A prediction is kept while the agent follows it and made
again after a removal or when the agent did something else.
"""

from __future__ import annotations

from typing import AbstractSet

from fast_downward.translate.sas_tasks import SASTask

from ..core.budget import Budget
from ..oracle import planner_config
from ..oracle.fd_search import Oracle, PlanResult
from ..oracle.planner_config import PlannerConfig
from .world import State

BLACKBOX_PLANNER = "lama-first"


def model_planner(threat: str, agent: PlannerConfig, options: dict) -> tuple[PlannerConfig, PlannerConfig | None]:
    """The planner the adversary simulates the agent with (and its fallback)."""
    if threat in ("informed", "agent-heuristic"):
        return agent, None
    if not options.get("planner") and not options.get("planner-alias"):
        return planner_config.from_text(BLACKBOX_PLANNER), None
    return planner_config.from_options(options)


class AgentModel:
    """The adversary's model of the agent: plans from any state, cached by (state, removals)."""

    def __init__(self, task: SASTask, primary: PlannerConfig, fallback: PlannerConfig | None, budget: Budget,
                 jobs: int | None, call_time_cap: float | None) -> None:
        self.oracle = Oracle(task, primary, budget, jobs=jobs, call_time_cap=call_time_cap)
        self.fallback = fallback

    def plan(self, state: State, removed: AbstractSet[int]) -> PlanResult:
        result = self.oracle.solve(frozenset(removed), initial=state)
        if result.status in ("timeout", "out-of-memory", "gave-up") and self.fallback is not None:
            self.oracle.switch_planner(self.fallback)  # the primary gives up here: it will elsewhere too
            self.fallback = None
            result = self.oracle.solve(frozenset(removed), initial=state)
        return result

    def known(self, state: State, removed: AbstractSet[int]) -> bool:
        """Was this re-plan simulated before (so asking again costs nothing)?"""
        return self.oracle.cached(frozenset(removed), state) is not None

    def close(self) -> None:
        self.oracle.close()


class Predictor:
    """The adversary's guess of the agent's remaining plan, kept up to date step by step."""

    def __init__(self, threat: str, model: AgentModel) -> None:
        self.threat = threat
        self.model = model
        self._guess: tuple[int, ...] | None = None
        self.hits = self.misses = 0

    def predict(self, state: State, removed: AbstractSet[int], agent_plan: tuple[int, ...]) -> tuple[int, ...] | None:
        """The plan the adversary believes the agent follows from `state` (None: it finds none)."""
        if self.threat == "informed":
            return agent_plan
        if self._guess is None:
            result = self.model.plan(state, removed)
            self._guess = result.plan if result.solved else None
        return self._guess

    def observe(self, op: int) -> None:
        """The agent applied `op`: a guess that named it stays (its rest), any other is made again."""
        if self._guess and self._guess[0] == op:
            self.hits += 1
            self._guess = self._guess[1:]
        else:
            self.misses += self._guess is not None
            self._guess = None

    def forget(self) -> None:
        """After a removal the agent re-plans: the guess is made again."""
        self._guess = None
