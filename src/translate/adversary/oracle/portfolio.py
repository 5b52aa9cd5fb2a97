"""`planner=auto`: which optimal search suits this task is found out on its first question.

No heuristic is best everywhere: on Stackelberg transport followers astar(lmcut()) took 12.8 s and
47 s of CPU for the optimum, astar(ipdb()) 1.5 s and 5.7 s, while on nomystery and floortile lmcut
is fastest and blind wins on tiny state spaces. The candidates (planner_config.OPTIMAL_PORTFOLIO,
all admissible, so any answer is the optimum) run side by side on the first question; the first
definitive answer stops the others, and its planner answers every later question of the attack.

Side by side costs CPU time, which FD's limits count (core/budget.py). So each candidate but the
first has a window (WINDOWS: seconds, and a share of the time left) after which it stops: blind
soon (it fills memory on large tasks), ipdb later (its pattern search takes seconds before it
pays off); lmcut, the former default, goes on to the end.
"""

from __future__ import annotations

import threading
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from typing import AbstractSet

from .fd_search import DEFINITIVE, Oracle, PlanResult

# candidate search -> (seconds, share of the time left): it stops at the smaller; absent: no window
WINDOWS = {"astar(ipdb())": (60.0, 0.20), "astar(blind())": (3.0, 0.02), "symbolic()": (60.0, 0.20)}


def race(oracle: Oracle, removed: AbstractSet[int] = frozenset(), cpu_limit: float | None = None) -> PlanResult:
    """The first question answered by whichever candidate of the oracle's portfolio is fastest on it;
    the oracle keeps that one as its planner. Each candidate gets at most `cpu_limit` CPU seconds.
    Without a portfolio, a plain call."""
    candidates = list(oracle.planner.portfolio)
    if not candidates:
        return oracle.solve(removed, cpu_limit=cpu_limit)
    started, remaining = time.monotonic(), oracle.budget.remaining()
    closes = {}
    for candidate in candidates[1:]:
        seconds, share = WINDOWS.get(candidate.name, (None, None))
        if seconds is not None:
            closes[candidate.name] = started + (seconds if remaining is None else min(seconds, share * remaining))
    stops = {candidate.name: threading.Event() for candidate in candidates}
    winner: PlanResult | None = None
    results: dict[str, PlanResult] = {}
    with ThreadPoolExecutor(max_workers=len(candidates)) as pool:
        running = {pool.submit(oracle.solve, removed, None, None, c, stops[c.name], None, cpu_limit): c
                   for c in candidates}
        while running:
            open_windows = [closes[c.name] for c in running.values()
                            if c.name in closes and not stops[c.name].is_set()]
            timeout = max(0.0, min(open_windows) - time.monotonic()) if open_windows else None
            done, _ = wait(running, timeout=timeout, return_when=FIRST_COMPLETED)
            now = time.monotonic()
            for candidate in running.values():
                if candidate.name in closes and now >= closes[candidate.name]:
                    stops[candidate.name].set()  # its window closed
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
