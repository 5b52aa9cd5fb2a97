"""A planning session for attacks that need the adversary's own plans (random-plan, bruteforce, ...).

It owns the oracle and applies the fallback rule once: when the primary planner gives up on
the task (time, memory, incomplete search), every later call uses the satisficing fallback.
"""

from __future__ import annotations

from typing import AbstractSet, Any, Sequence

from ..core.method import AttackContext
from ..core.spec import Key, positive_float, positive_int
from . import planner_config
from .fd_search import DEFINITIVE, Oracle, PlanResult

PLANNING_KEYS: tuple[Key, ...] = planner_config.PLANNER_KEYS + (
    Key("jobs", positive_int, None, "parallel planner calls (default: number of cores)"),
    Key("planner-time", positive_float, None, "seconds per planner call (default: what the budget leaves)"),
)


class PlanningSession:
    def __init__(self, context: AttackContext) -> None:
        options = context.spec.options
        self.primary, self.fallback = planner_config.from_options(options)
        self.context = context
        self.oracle = Oracle(context.task, self.primary, context.budget, jobs=options.get("jobs"),
                             call_time_cap=options.get("planner-time"))
        self.fallback_used = False
        self.fallback_reason = ""

    def close(self) -> None:
        self.oracle.close()

    def plan(self, removed: AbstractSet[int] = frozenset()) -> PlanResult:
        """The adversary's plan for the task minus `removed`, switching to the fallback if needed."""
        cap = self.oracle.call_time_cap
        remaining = self.context.budget.remaining()
        if cap is None and remaining is not None and self.fallback and not self.fallback_used:
            cap = remaining / 3  # leave the fallback time to work
        result = self.oracle.solve(removed, time_limit=cap)
        if result.status not in DEFINITIVE and self.fallback and not self.fallback_used:
            self.fallback_used = True
            self.fallback_reason = f"{self.primary.name}: {result.status}"
            self.context.log(f"Adversary planner {self.primary.name} {result.status}; "
                             f"falling back to {self.fallback.name}")
            self.oracle.switch_planner(self.fallback)
            result = self.oracle.solve(removed)
        return result

    def plan_many(self, removal_sets: Sequence[AbstractSet[int]]) -> list[PlanResult]:
        return self.oracle.solve_many(removal_sets)

    def report(self) -> dict[str, Any]:
        stats = self.oracle.stats
        return {"planner": self.oracle.planner.name, "planner_primary": self.primary.name,
                "planner_fallback_used": self.fallback_used, "planner_fallback_reason": self.fallback_reason,
                "planner_calls": stats.calls, "planner_cache_hits": stats.cache_hits,
                "planner_seconds": round(stats.seconds, 3), "planner_results": dict(stats.by_status)}

