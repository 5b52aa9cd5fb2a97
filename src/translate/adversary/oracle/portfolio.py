"""`planner=auto`: which optimal search suits this task is found out on its first question.

No heuristic is best everywhere: on a Stackelberg transport task astar(lmcut()) took 12.8 s of CPU
for the follower's optimum, astar(ipdb()) 1.5 s and astar(blind()) 2.0 s, while on nomystery lmcut
is the fastest. The candidates (planner_config.OPTIMAL_PORTFOLIO, all admissible, so any answer is
the optimum) take turns on the same question with caps that double each round (0.25 s, 0.5 s, ...);
the first to answer definitively wins and answers every later question of the attack. The cost is
bounded: at most about (candidates x 2) times the winner's own time on the first question.
"""

from __future__ import annotations

from typing import AbstractSet

from .fd_search import DEFINITIVE, MEMORY, TIMEOUT, UNSUPPORTED, Oracle, PlanResult

FIRST_CAP_S, GROWTH = 0.25, 2.0


def race(oracle: Oracle, removed: AbstractSet[int] = frozenset()) -> PlanResult:
    """The first question answered by whichever candidate of the oracle's portfolio is fastest on it;
    the oracle keeps that one as its planner. Without a portfolio, a plain call."""
    candidates = list(oracle.planner.portfolio)
    if not candidates:
        return oracle.solve(removed)
    cap, result = FIRST_CAP_S, None
    while candidates:
        for candidate in list(candidates):
            oracle.switch_planner(candidate)
            result = oracle.solve(removed, time_limit=cap)
            if result.status in DEFINITIVE:
                return result
            if result.status in (MEMORY, UNSUPPORTED):
                candidates.remove(candidate)  # it will not do better with more time
            elif result.status != TIMEOUT or oracle.budget.expired():
                return result
        cap *= GROWTH
    return result
