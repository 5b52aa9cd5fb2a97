"""`planner=auto`: which optimal search suits this task is found out on its first question.

No heuristic is best everywhere: on a Stackelberg transport task astar(lmcut()) took 12.8 s of CPU
for the follower's optimum, astar(ipdb()) 1.5 s and astar(blind()) 2.0 s, while on nomystery lmcut
is fastest. The candidates (planner_config.OPTIMAL_PORTFOLIO, all admissible, so any answer is the
optimum) run side by side on the first question; the first definitive answer stops the others, and
its planner answers every later question of the attack.

Side by side costs CPU time, which FD's limits count (core/budget.py): three searches burn a time
limit three times as fast. So the race is short: when no candidate has answered within its window
(RACE_WINDOW_S, at most RACE_SHARE of the time left), the others stop and the first candidate
(lmcut, the former default) goes on alone.
"""

from __future__ import annotations

import threading
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from typing import AbstractSet

from .fd_search import DEFINITIVE, Oracle, PlanResult

RACE_WINDOW_S, RACE_SHARE = 5.0, 0.05


def race(oracle: Oracle, removed: AbstractSet[int] = frozenset()) -> PlanResult:
    """The first question answered by whichever candidate of the oracle's portfolio is fastest on it;
    the oracle keeps that one as its planner. Without a portfolio, a plain call."""
    candidates = list(oracle.planner.portfolio)
    if not candidates:
        return oracle.solve(removed)
    remaining = oracle.budget.remaining()
    window = RACE_WINDOW_S if remaining is None else min(RACE_WINDOW_S, RACE_SHARE * remaining)
    stops = {candidate.name: threading.Event() for candidate in candidates}
    winner: PlanResult | None = None
    with ThreadPoolExecutor(max_workers=len(candidates)) as pool:
        running = {pool.submit(oracle.solve, removed, None, None, c, stops[c.name]): c for c in candidates}
        results: dict[str, PlanResult] = {}
        closes, closed = time.monotonic() + window, False
        while running:
            timeout = None if closed else max(0.0, closes - time.monotonic())
            done, _ = wait(running, timeout=timeout, return_when=FIRST_COMPLETED)
            if not done and not closed:  # the window closed: the first candidate goes on alone
                closed = True
                for candidate in candidates[1:]:
                    stops[candidate.name].set()
            for future in done:
                candidate = running.pop(future)
                results[candidate.name] = future.result()
                if winner is None and results[candidate.name].status in DEFINITIVE:
                    winner = results[candidate.name]
                    oracle.switch_planner(candidate)
                    for stop in stops.values():
                        stop.set()  # the others end within CANCEL_POLL_S
    if winner is not None:
        return winner
    # nobody answered (time, memory, unsupported): the first candidate's answer says why
    oracle.switch_planner(candidates[0])
    return results[candidates[0].name]
