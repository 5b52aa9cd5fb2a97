"""`planner=auto`: which optimal search suits this task is found out on its first question.

No heuristic is best everywhere: on a Stackelberg transport task astar(lmcut()) took 12.8 s of CPU
for the follower's optimum, astar(ipdb()) 1.5 s and astar(blind()) 2.0 s, while on nomystery lmcut
is fastest. The candidates (planner_config.OPTIMAL_PORTFOLIO, all admissible, so any answer is the
optimum) run side by side on the first question; the first definitive answer stops the others, and
its planner answers every later question of the attack. The price is bounded: the candidates'
CPU time until the winner finishes (with fewer cores than candidates, the winner runs slower by
that factor), paid once per attack.
"""

from __future__ import annotations

import threading
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from typing import AbstractSet

from .fd_search import DEFINITIVE, Oracle, PlanResult


def race(oracle: Oracle, removed: AbstractSet[int] = frozenset()) -> PlanResult:
    """The first question answered by whichever candidate of the oracle's portfolio is fastest on it;
    the oracle keeps that one as its planner. Without a portfolio, a plain call."""
    candidates = list(oracle.planner.portfolio)
    if not candidates:
        return oracle.solve(removed)
    cancel = threading.Event()
    with ThreadPoolExecutor(max_workers=len(candidates)) as pool:
        running = {pool.submit(oracle.solve, removed, None, None, c, cancel): c for c in candidates}
        results: dict = {}
        while running:
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in done:
                candidate = running.pop(future)
                result = future.result()
                results[candidate.name] = result
                if result.status in DEFINITIVE and not cancel.is_set():
                    cancel.set()  # the others stop within CANCEL_POLL_S
                    oracle.switch_planner(candidate)
                    winner = result
        if cancel.is_set():
            return winner
    # nobody answered (time, memory, unsupported): the first candidate's answer says why
    oracle.switch_planner(candidates[0])
    return results[candidates[0].name]
