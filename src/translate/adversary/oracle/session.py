"""A planning session for attacks that need the adversary's own plans (random-plan, bruteforce, ...).

It owns the oracle and applies the fallback rule, the one place it is written: when the primary
planner gives up on the task (time, memory, incomplete search), every later call uses the
satisficing fallback. Attacks and window-table building (one session per training task) use it.
"""

from __future__ import annotations

from typing import AbstractSet, Any, Callable, Sequence

from fast_downward.translate.sas_tasks import SASTask

from ..core.budget import Budget
from ..core.method import AttackContext
from ..core.spec import Key, positive_float, positive_int
from ..relaxed.dead_ends import H2_PROOF, DeadEnds
from . import planner_config
from .fd_search import DEFINITIVE, TIMEOUT, UNSOLVABLE, Oracle, PlanResult
from .planner_config import PlannerConfig
from .portfolio import race

PLANNING_KEYS: tuple[Key, ...] = planner_config.PLANNER_KEYS + (
    Key("jobs", positive_int, None, "parallel planner calls (default: the cores this process may use)"),
    Key("planner-time", positive_float, None, "seconds per planner call (default: what the budget leaves)"),
)


class PlanningSession:
    """The oracle of one task with the fallback rule; `for_attack` reads the planner keys of a SPEC."""

    def __init__(self, task: SASTask, primary: PlannerConfig, fallback: PlannerConfig | None,
                 budget: Budget, jobs: int | None = None, call_time_cap: float | None = None,
                 log: Callable[[str], None] | None = None, primary_cap: float | None = None) -> None:
        self.primary, self.fallback = primary, fallback
        # CPU seconds per call the primary gets before the fallback takes over: CPU, not wall-clock, so
        # that what the attack finds does not depend on what else runs on the machine
        self.primary_cap = primary_cap
        self.budget = budget
        self.log = log or (lambda line: None)
        self.oracle = Oracle(task, primary, budget, jobs=jobs, call_time_cap=call_time_cap)
        self.fallback_used = False
        self.fallback_reason = ""
        self._dead_ends: DeadEnds | None = None  # built when plan_many(h2=True) first asks
        self.h2_dead_ends = 0  # re-plans answered by h^2 instead of a search

    @classmethod
    def for_attack(cls, context: AttackContext) -> PlanningSession:
        options = context.spec.options
        primary, fallback = planner_config.from_options(options)
        return cls(context.task, primary, fallback, context.budget, jobs=options.get("jobs"),
                   call_time_cap=options.get("planner-time"), log=context.log)

    def close(self) -> None:
        self.oracle.close()

    def plan(self, removed: AbstractSet[int] = frozenset()) -> PlanResult:
        """The adversary's plan for the task minus `removed`, switching to the fallback if needed."""
        cap = self.oracle.call_time_cap
        remaining = self.budget.remaining()
        if cap is None and remaining is not None and self.fallback and not self.fallback_used:
            cap = remaining / 3  # leave the fallback time to work
        if self.oracle.planner.portfolio:  # the first question picks the search (oracle/portfolio.py)
            result = race(self.oracle, removed, cpu_limit=self._primary_cpu())
        else:
            result = self.oracle.solve(removed, time_limit=cap, cpu_limit=self._primary_cpu())
        if result.status not in DEFINITIVE and self.fallback and not self.fallback_used:
            self.fallback_used = True
            self.fallback_reason = f"{self.primary.name}: {result.status}"
            self.log(f"Adversary planner {self.primary.name} {result.status}; "
                             f"falling back to {self.fallback.name}")
            self.oracle.switch_planner(self.fallback)
            result = self.oracle.solve(removed)
        return result

    def plan_many(self, removal_sets: Sequence[AbstractSet[int]], h2: bool = False) -> list[PlanResult]:
        """Re-plans in parallel, in input order. With `h2`, a set that h^2 proves to leave no plan is
        answered unsolvable without a search: asked first on small tasks, after the search ran out of
        time on larger ones. An exhausted optimal search proves the same only after a full state space:
        on data-network p02 (k=2, keep=solvable) blind A* spent its 2 s cap on two such sets."""
        if not h2:
            return self.oracle.solve_many(removal_sets, cpu_limit=self._primary_cpu())
        dead = self._dead_end_check()
        first = [dead.ask_first and dead.is_dead(removed) for removed in removal_sets]
        searched = iter(self.oracle.solve_many([removed for removed, known in zip(removal_sets, first) if not known],
                                               cpu_limit=self._primary_cpu()))
        replies = []
        for removed, known in zip(removal_sets, first):
            reply = None if known else next(searched)
            if known or (reply.status == TIMEOUT and dead.available and not dead.ask_first and dead.is_dead(removed)):
                self.h2_dead_ends += 1
                reply = PlanResult(UNSOLVABLE, message=H2_PROOF)
            replies.append(reply)
        return replies

    def _dead_end_check(self) -> DeadEnds:
        if self._dead_ends is None:
            self._dead_ends = DeadEnds(self.oracle.task)
        return self._dead_ends

    def plan_fallback(self, removed: AbstractSet[int], cpu_limit: float | None = None) -> PlanResult | None:
        """One call of the fallback planner (not the primary's cap; `cpu_limit` CPU seconds if given), the
        session's planner left as it is: a plan where the primary only bounded the cost. None without a fallback."""
        if not self.fallback:
            return None
        return self.oracle.solve(removed, planner=self.fallback, cpu_limit=cpu_limit)

    def _primary_cpu(self) -> float | None:
        """The primary's own CPU cap while the primary still plans and a fallback is there to take over."""
        if self.primary_cap is None or self.fallback_used or not self.fallback:
            return None
        return self.primary_cap

    def report(self) -> dict[str, Any]:
        stats = self.oracle.stats
        return {"planner": self.oracle.planner.name, "planner_primary": self.primary.name,
                "planner_fallback_used": self.fallback_used, "planner_fallback_reason": self.fallback_reason,
                "planner_calls": stats.calls, "planner_cache_hits": stats.cache_hits,
                "planner_h2_dead_ends": self.h2_dead_ends,
                "planner_seconds": round(stats.seconds, 3), "planner_results": dict(stats.by_status)}

