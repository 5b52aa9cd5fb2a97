"""`planner=auto`: which optimal search suits this task is found out on its first question.

No heuristic is best everywhere: on Stackelberg transport followers astar(lmcut()) took 12.8 s and
47 s of CPU for the optimum, astar(ipdb()) 1.5 s and 5.7 s, while on nomystery lmcut is fastest,
blind wins on tiny state spaces, and on floortile our BDD search (symbolic/) answers in 4 s where
lmcut takes 17 s. The candidates (planner_config.portfolio_searches(), all optimal, so any answer is
the optimum) run side by side on the first question; the first definitive answer stops the others (blind's
after a short wait for an informed search's, GRACE), and its planner answers every later question of the attack. Two later questions are raced again among the
others: one the winner runs out of memory on (replace_after_memory), and the first bounded probe of an
exact attack (relaxed/interdiction.py) it runs out of its short time cap on (race_again).

Side by side costs CPU time, which FD's limits count (core/budget.py). So each candidate but the
first has a window (WINDOWS: seconds, and a share of the time left) after which it stops: blind
soon (it fills memory on large tasks), ipdb later (its pattern search takes seconds before it
pays off); lmcut, the former default, goes on to the end. The others start 30 ms later (STARTS); on one core
lmcut starts once at most one other is left, or later at the latest (ONE_CORE_STARTS).
Side by side costs memory too: each candidate but the first stops once it holds more than its memory
window (MEMORY_WINDOWS), and once they hold more than RACE_MEMORY_MB together the one that started last
stops, so four searches at once do not hold four searches' worth of memory.
"""

from __future__ import annotations

import threading
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from typing import AbstractSet, Callable, Sequence

from ...resources import available_cores
from ..core.budget import MIN_CALL_S
from .fd_search import DEFINITIVE, SKIPPED, TIMEOUT, Oracle, PlanResult
from .planner_config import PlannerConfig
from .processes import CANCEL_POLL_S, CallStop, SharedWindow

# candidate search -> (seconds, share of the time left): it stops at the smaller; absent: no window.
WINDOWS = {"astar(ipdb())": (60.0, 0.20), "astar(blind())": (2.0, 0.02), "symbolic()": (60.0, 0.20)}
# candidate -> when it starts (seconds, share of the time left, the smaller), its window counted from then.
# The others start 30 ms after lmcut: on a task lmcut answers at once (most of a first attack on a small
# domain: logistics00 probLOGISTICS-4-0, 13 ms alone) three searches started together took 30 ms.
# The symbolic search started at 2 s until db8b918, when blind stopped (they had overlapped for a second, blind
# at 59 MB: a frontier peak of 168 MB instead of 133). Its first call runs the whole task's backward search
# (symbolic/distances.py; floortile p01-4-3-2's takes 1.1 s alone), with which every later question is cheap, and
# it took 2.9 s beside lmcut, ipdb and blind. Starting at 30 ms, with blind stopped at 32 MB (MEMORY_WINDOWS),
# floortile p01-4-3-2's frontier took 6.5-8.0 s instead of 8.9-10.3 (robustness-curve.py, three runs each,
# alternating, on a loaded day); method=exact,k=1,keep=solvable on the 3 smallest tasks of the 7 paper domains
# (misc/benchmarks/exact_speed.py, 60 s) took 332.6 s in all instead of 356.0, the same 15 proved; tasks lmcut
# answers within a second took up to 0.4 s more (data-network p09 1.1 -> 1.5 s). Without blind, tetris p05-6 took
# 40 s and was not proved (blind answers it in 0.47 s alone, lmcut in 11 s; the symbolic search fills CUDD's cap).
STARTS = {"symbolic()": (0.03, 0.01), "astar(ipdb())": (0.03, 0.01), "astar(blind())": (0.03, 0.01)}
# On one core (taskset, a one-core Slurm job, stackelberg_frontier.py --concurrent) the candidates share it, and
# each one that loses costs the winner its share: racing took 2.8x the fastest candidate alone on floortile
# p01-4-3-2 (compiled; the symbolic search wins) and 3.2-3.9x on Stackelberg transport p02 (ipdb), the whole
# frontier, 20 tasks' median 1.53x (misc/benchmarks/one_core_race.py). There lmcut, which has no window, is the
# slowest where it loses (15-52 s on transport where ipdb takes 1-6 s; over 55 s on floortile), and it wins
# alone only where the others stop early (nomystery prob06: the symbolic search out of memory, blind at its
# window; lmcut 34-44 s) or answer about as fast (tiny tasks). So on one core such a candidate starts once at
# most one other is still in the race, or at the latest after (seconds, share of the time left, the smaller).
# Paired runs, old and new at once on a core each, 300 s, the 20 tasks twice: 0.91x the time (geometric mean;
# floortile 0.72x, transport p02 0.68-0.82x, hiking ptesting-2-4-3 0.73x), tasks under a second where lmcut
# had answered first up to 0.35 s slower (1.2x), the same frontiers.
ONE_CORE_STARTS = {"astar(lmcut())": (10.0, 0.05)}
# candidate -> the resident MB it may hold while racing (the winner, after, has no window): one that
# outgrows it stops and answers "out of memory". On nomystery-tc1 prob20 (Stackelberg) lmcut answers
# in 12 MB while the symbolic search grew to 344 MB and ipdb to 135 MB; where they win they held
# about 55 MB (symbolic: floortile p01-4-3-2, hiking ptesting-2-4-3) and 89 MB (ipdb: transport-tc1 p03).
# ipdb and the symbolic search have none of their own: RACE_MEMORY_MB holds them, alone or together.
# Blind answered within 20 MB where it won (tetris p05-6 16 MB, where lmcut takes 11 s and the symbolic search
# fills CUDD's cap; Stackelberg nomystery-tc8 prob17 17 MB, hiking ptesting-2-2-3 11 MB), while on floortile
# p01-4-3-2 it reaches 32 MB after 0.7 s alone and 64 MB (its window until 465063d) after 2.2 s, beside the others'.
MEMORY_WINDOWS = {"astar(blind())": 32.0}
# The resident MB the candidates but the first may hold together; over it, the one that started last stops
# (processes.SharedWindow). On nomystery-tc4 prob20 (Stackelberg) lmcut answers after 7 s while ipdb grew to
# 94 MB and the symbolic search to 129 MB beside it: the frontier's peak was 293 MB. Losers held together at most
# 92 MB on floortile p01-4-3-2 (compiled: ipdb 42, symbolic 50, winning) and 86 MB (blind 61, ipdb 25); on
# transport-tc1 p03, where ipdb wins with 70 MB, the symbolic search beside it reached 66 MB. One candidate
# alone is held to it too (exempt, with 128 MB windows of their own for ipdb and the symbolic search,
# nomystery-tc1 prob20's peak was 223 MB instead of 200).
RACE_MEMORY_MB = 112.0
# candidate -> the share of the race's time so far that the race waits, once it has answered first, for another
# candidate's answer; one that comes in time serves the attack instead. Blind is the fastest judge of a small first
# question and the worst of the larger ones after it: on Stackelberg nomystery-tc8 prob17 blind, ipdb and lmcut
# answer the first question within about 0.1 s of one another (blind won 2 of 4 races), and where blind won, its
# second question took 8 s and its third ran out of the 30 s the frontier had (ipdb's frontier: 11-12 s).
GRACE = {"astar(blind())": 0.5}
RACE_AGAIN_SHARE = 0.1  # of the time left: the most a second race on a timed-out probe may take (race_again)


def race(oracle: Oracle, removed: AbstractSet[int] = frozenset(), cpu_limit: float | None = None,
         bound: float | None = None, time_limit: float | None = None,
         candidates: Sequence[PlannerConfig] | None = None) -> PlanResult:
    """The first question answered by whichever candidate of the oracle's portfolio (or of `candidates`)
    is fastest on it (a GRACE candidate answering first waits a moment for another); the oracle keeps that one
    as its planner. Each candidate gets at most `cpu_limit`
    CPU seconds and `time_limit` seconds. Without a portfolio, a plain call."""
    candidates = list(oracle.planner.portfolio if candidates is None else candidates)
    if not candidates:
        return oracle.solve(removed, bound, time_limit, cpu_limit=cpu_limit)
    started, remaining = time.monotonic(), oracle.budget.remaining()
    delays, late = _delays(candidates, remaining, available_cores())
    joins = {name: threading.Event() for name in late}  # set: a late candidate may start now
    closes = {}
    for candidate in candidates[1:]:
        if candidate.name in WINDOWS:
            closes[candidate.name] = (started + delays.get(candidate.name, 0.0)
                                      + _seconds(WINDOWS[candidate.name], remaining))
    shared = SharedWindow(RACE_MEMORY_MB)
    later = sorted(candidates[1:], key=lambda c: delays.get(c.name, 0.0))  # stable: list order breaks ties
    stops = {candidates[0].name: CallStop()}
    stops.update({c.name: CallStop(MEMORY_WINDOWS.get(c.name), shared, rank) for rank, c in enumerate(later, 1)})
    winner: PlanResult | None = None
    first: tuple[PlannerConfig, PlanResult] | None = None  # a GRACE candidate's answer, held until `grace_until`
    grace_until = 0.0
    results: dict[str, PlanResult] = {}

    def decide(candidate: PlannerConfig, result: PlanResult) -> PlanResult:
        oracle.switch_planner(candidate)
        for stop in stops.values():
            stop.set()  # the others end within CANCEL_POLL_S
        return result

    with ThreadPoolExecutor(max_workers=len(candidates)) as pool:
        running = {pool.submit(_after, delays.get(c.name, 0.0), stops[c.name], c.name,
                               lambda c=c: oracle.solve(removed, bound, time_limit, c, stops[c.name], None, cpu_limit),
                               joins.get(c.name)): c
                   for c in candidates}
        while running:
            if sum(c.name not in joins for c in running.values()) <= 1:
                for join in joins.values():
                    join.set()
            deadlines = [closes[c.name] for c in running.values() if c.name in closes and not stops[c.name].is_set()]
            deadlines += [grace_until] if first else []
            timeout = max(0.0, min(deadlines) - time.monotonic()) if deadlines else None
            done, _ = wait(running, timeout=timeout, return_when=FIRST_COMPLETED)
            now = time.monotonic()
            for candidate in running.values():
                if candidate.name in closes and now >= closes[candidate.name]:
                    stops[candidate.name].set()  # its window closed
            for future in done:
                candidate = running.pop(future)
                results[candidate.name] = future.result()
                if winner is not None or results[candidate.name].status not in DEFINITIVE:
                    continue
                if first is None and candidate.name in GRACE and running:
                    first = (candidate, results[candidate.name])
                    grace_until = now + GRACE[candidate.name] * (now - started)
                else:
                    winner = decide(candidate, results[candidate.name])
            if winner is None and first is not None and (now >= grace_until or not running):
                winner = decide(*first)
    oracle.on_memory = replace_after_memory
    if winner is not None:
        return winner
    # nobody answered (time, memory, unsupported): the first candidate's answer says why
    oracle.switch_planner(candidates[0])
    return results[candidates[0].name]


def _delays(candidates: Sequence[PlannerConfig], remaining: float | None,
            cores: int) -> tuple[dict[str, float], set[str]]:
    """When each candidate starts at the latest (seconds after the race's start; absent: at once), and which
    of them start earlier once at most one other is left: STARTS for all but the first, and on one core
    ONE_CORE_STARTS, unless that would leave no candidate starting at once."""
    delays = {c.name: _seconds(STARTS[c.name], remaining) for c in candidates[1:] if c.name in STARTS}
    late = {c.name for c in candidates if c.name in ONE_CORE_STARTS} if cores == 1 else set()
    if late and all(c.name in late for c in candidates):
        late = set()
    delays.update({name: _seconds(ONE_CORE_STARTS[name], remaining) for name in late})
    return delays, late


def _seconds(setting: tuple[float, float], remaining: float | None) -> float:
    """A (seconds, share of the time left) setting: the smaller of the two."""
    seconds, share = setting
    return seconds if remaining is None else min(seconds, share * remaining)


def _after(delay: float, stop: CallStop, name: str, call: Callable[[], PlanResult],
           join: threading.Event | None = None) -> PlanResult:
    """`call()` once `delay` seconds have passed (or `join` is set), unless the race ended before; after it,
    the call holds nothing of the race's shared memory window."""
    until = time.monotonic() + delay
    while delay > 0 and not (join is not None and join.is_set()):
        left = until - time.monotonic()
        if left <= 0:
            break
        if stop.wait(left if join is None else min(left, CANCEL_POLL_S)):
            return PlanResult(SKIPPED, planner=name, message="the race ended before its start")
    try:
        return call()
    finally:
        stop.release()


def replace_after_memory(oracle: Oracle, failed: PlannerConfig, removed: AbstractSet[int], bound: float | None,
                         time_limit: float | None, cpu_limit: float | None, result: PlanResult) -> PlanResult:
    """A question the race's winner ran out of memory on, raced again among the other candidates; the
    winner serves the rest of the attack. The race judges by the first question alone, and blind A*,
    fastest on nomystery-tc8 prob17's unattacked task (0.66 s), filled 4 GB on its third question."""
    others, replaced = oracle.mark_failed(failed)
    if replaced:
        return oracle.solve(removed, bound, time_limit, cpu_limit=cpu_limit)
    if not others:
        return result
    return race(oracle, removed, cpu_limit=cpu_limit, bound=bound, time_limit=time_limit, candidates=others)


def race_again(oracle: Oracle, removed: AbstractSet[int], bound: float | None, time_limit: float,
               result: PlanResult) -> PlanResult:
    """A capped question the race's winner ran out of time on, raced among the other candidates with the
    same cap; one that answers serves the rest of the attack, else the winner stays (and `result`,
    whose f-layer bound may still count, is the answer). The first question can be a poor judge: on
    hiking ptesting-2-2-3 (compiled) ipdb and blind answer it within 0.5 s of each other, and when
    ipdb wins, the frontier's probe (bound 11, 3-4 s cap) times out where blind answers it in 0.7-1.1 s,
    and four more questions follow (frontier 7.6-9.3 s instead of 3.1-4.6 s). Where no one answers it,
    the second race costs at most RACE_AGAIN_SHARE of the time left (the cap grows with the first
    question's time: 100 s where that took 50 s)."""
    if result.status != TIMEOUT or oracle.budget.expired():
        return result
    winner = oracle.planner
    others = oracle.other_candidates(winner)
    if winner.portfolio or not others:
        return result
    remaining = oracle.budget.remaining()
    limit = time_limit if remaining is None else min(time_limit, RACE_AGAIN_SHARE * remaining)
    if limit <= MIN_CALL_S:  # so little would count as the budget's end (Oracle.solve)
        return result
    answer = race(oracle, removed, bound=bound, time_limit=limit, candidates=others)
    if answer.status in DEFINITIVE:
        return answer
    oracle.switch_planner(winner)  # nobody did better: the first race's winner goes on
    return result
