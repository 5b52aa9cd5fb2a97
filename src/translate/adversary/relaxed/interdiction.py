"""Exact operator interdiction by implicit hitting sets over plans.

A removal set S gives optimal cost >= T exactly when S meets every plan cheaper than T.
We keep a pool of plans (as operator sets), pick a small set hitting every pooled plan
cheaper than the target, and ask FD's optimal search about the task without it: either a
cheaper plan survives (a new pool member) or S reaches a new best cost and the target rises.
When no set of size <= k hits the pool, the best cost found is optimal. The pool stays valid
across budgets, so a robustness curve for k = 0..K reuses it.

Before any planner call, both questions ask the delete relaxation for a landmark of size <= k
(`relaxed_landmarks`): removing one leaves no plan, the largest possible cost, so the answer is
optimal and proved with no search at all (not even of the unattacked task).

With a log, both questions report their figures every few seconds (core/progress_log.py).
"""

from __future__ import annotations

import math
import threading
from collections import Counter
from dataclasses import dataclass, field
from itertools import islice
from typing import Any, Callable, Iterable

from ..core.progress_log import ProgressLog
from .hitting_sets import hitting_sets
from .dead_ends import H2_PROOF, DeadEnds
from ..oracle.fd_search import SOLVED, TIMEOUT, UNSOLVABLE, Oracle, PlanResult, parallel_map
from ..oracle.portfolio import race, race_again
from .reachability import RelaxedTask, goal_holds_initially
from ..core.removal import RemovalModel, plain_model
from .landmarks import RelaxedLandmarks


@dataclass
class Outcome:
    """The best removal set found for one question, and whether it was proved."""

    removed: frozenset[int]
    cost: float | None  # optimal cost after removal (best found if not proved); None: unsolvable or unknown
    proved: bool
    lower: float | None = None  # best cost reached (inf = unsolvable)
    upper: float | None = None  # no removal set reaches more (None = unknown)
    evidence: list[dict[str, Any]] = field(default_factory=list)
    unsolvable: bool = False  # no plan after removal, proved (FD's optimal search or h^max infinite)
    failure: str | None = None  # why the question was left open: the oracle's status (timeout, ...)


PROBE_TIME_FACTOR, PROBE_TIME_MIN_S = 2.0, 0.2
QUICK_SEARCH_S = 1.0  # a search still running after this long first asks h^2 for a dead end
H_MAX, H_2 = "h^max infinite", H2_PROOF  # unsolvability proved without a search
PROBE_CANDIDATES = 50  # candidate removal sets refuted together by one probe (see _probe)


class InterdictionSolver:
    """Answers 'best k removals' and 'fewest removals to unsolvability' on one task."""

    def __init__(self, oracle: Oracle, log: Callable[[str], None] | None = None,
                 model: RemovalModel | None = None) -> None:
        self.oracle = oracle
        self.model = model or plain_model([op.name for op in oracle.task.operators], 0)
        self.relaxed = RelaxedTask(oracle.task)
        self.goal_initially = goal_holds_initially(oracle.task)
        self.landmarks = RelaxedLandmarks(self.relaxed, self.model)
        self.dead_ends = DeadEnds(oracle.task)
        self.planner_choice: str | None = None  # planner=auto: the search the first question chose
        self.nogoods: list[frozenset[int]] = []  # keep=solvable: unit sets that leave no plan (and supersets)
        self._units_of: dict[frozenset[int], frozenset[int]] = {}  # pooled plan -> the units meeting it
        self.pool: dict[frozenset[int], float] = {}
        self._lock = threading.Lock()
        self.calls = 0
        self.refuted = 0  # candidate removal sets shown to leave a plan no dearer than the target
        self.progress = ProgressLog(log)
        self._status: Callable[[], str] = lambda: "interdiction"  # what the current question reports
        self._base: PlanResult | None = None
        self._probing = True  # per question: off after the first probe that refutes nothing
        self._raced_again = False  # planner=auto: a probe the winner timed out on was raced among the others

    @property
    def base(self) -> PlanResult:
        """The unattacked task's optimal plan, searched for on first use."""
        if self._base is None and self.goal_initially:
            self._base = PlanResult(SOLVED, cost=0.0, plan=(), message="goal holds initially")
        if self._base is None:
            self._base = self._solve(frozenset(), [])
        return self._base

    @property
    def base_cost(self) -> float | None:
        """The unattacked optimal cost if it was needed (and found), without searching for it."""
        if self.goal_initially:
            return 0.0
        return None if self._base is None else self._base.cost

    def _relaxed_landmark(self, limit: int, label: str) -> frozenset[int] | None:
        def expired() -> bool:  # called between relaxed plans: the place to report this phase
            self.progress.maybe(lambda: f"{label}: relaxed landmark search, "
                                        f"{len(self.landmarks.plans)} relaxed plans")
            return self.oracle.budget.expired()
        landmark, _ = self.landmarks.smallest(limit, expired)
        return landmark

    def _figures(self) -> str:
        return (f"{self.calls} planner calls, {len(self.pool)} plans pooled, "
                f"{self.refuted} candidates refuted")

    def _landmark_evidence(self, landmark: frozenset[int]) -> dict[str, Any]:
        return {"removed": sorted(landmark), "status": UNSOLVABLE, "cost": None,
                "by": "relaxed landmark", "relaxed_plans": len(self.landmarks.plans)}

    def _candidates(self, plans: Callable[[], list[frozenset[int]]], size: int, target: float,
                    evidence: list[dict[str, Any]]) -> list[frozenset[int]]:
        """The next hitting sets (size <= `size`) of `plans()` to test, one per oracle job (searched side
        by side: on 2 cores, floortile p01-4-3-2's 11 questions at k=1 took 6 rounds), none when none
        is left.

        While probes pay off, a probe first tries to refute up to PROBE_CANDIDATES of them at once
        with a plan no dearer than `target` (inf: any plan) that avoids their union."""
        while True:
            self.progress.maybe(self._status)  # between planner calls, figures up to date
            options = list(islice(hitting_sets(plans(), size, self.model.weights, self.nogoods), PROBE_CANDIDATES))
            if not options:
                return []
            if self._probing and len(options) > 1:
                if self._probe(self.model.operators_of(frozenset().union(*options)), target, evidence):
                    self.refuted += len(options)
                    continue
                self._probing = False
            return options[:max(1, self.oracle.jobs)]

    def _unit_sets(self, plans: Iterable[frozenset[int]]) -> list[frozenset[int]]:
        """Each plan (operators) as the units that break it, worked out once per plan."""
        found = []
        for plan in plans:
            if plan not in self._units_of:
                self._units_of[plan] = self.model.units_meeting(plan)
            found.append(self._units_of[plan])
        return found

    def _solve_all(self, candidates: list[frozenset[int]], evidence: list[dict[str, Any]]) -> list[PlanResult]:
        """`_solve` for each candidate, the oracle's jobs at a time; results in order."""
        return parallel_map(lambda units: self._solve(units, evidence), [(c,) for c in candidates],
                            self.oracle.jobs)

    def _solve(self, units: frozenset[int], evidence: list[dict[str, Any]]) -> PlanResult:
        removed = self.model.operators_of(units)
        if not self.relaxed.goal_reachable(removed):
            result = PlanResult(UNSOLVABLE, message=H_MAX)
        elif self.dead_ends.known_dead(removed):
            result = PlanResult(UNSOLVABLE, message=H_2)
        else:
            result = self._search(removed)
        if result.status == SOLVED:
            with self._lock:
                key = frozenset(result.plan)
                self.pool[key] = min(result.cost, self.pool.get(key, math.inf))
        by = {H_MAX: "relaxation", H_2: "h^2"}.get(result.message, "fd")
        evidence.append({"removed": sorted(units), "status": result.status, "cost": result.cost, "by": by})
        return result

    def _search(self, removed: frozenset[int]) -> PlanResult:
        """FD's optimal search, after h^2 was asked whether the goal is unreachable (relaxed/dead_ends.py):
        it proves in milliseconds what an exhausted state space proves in minutes. On large tasks,
        where h^2 itself takes time, only searches still running after QUICK_SEARCH_S ask it."""
        if self.dead_ends.ask_first and self.dead_ends.is_dead(removed):
            return PlanResult(UNSOLVABLE, message=H_2)
        self._count_call()
        if self.oracle.planner.portfolio:  # planner=auto: the first question picks the search
            result = race(self.oracle, removed)
            self.planner_choice = self.oracle.planner.name
            return result
        cap = self.oracle.call_time_cap
        asks_later = self.dead_ends.available and not self.dead_ends.ask_first \
            and (cap is None or cap > QUICK_SEARCH_S)
        if not asks_later:
            return self.oracle.solve(removed)
        quick = self.oracle.solve(removed, time_limit=QUICK_SEARCH_S)
        if quick.status != TIMEOUT or self.oracle.budget.expired():
            return quick
        if self.dead_ends.is_dead(removed):
            return PlanResult(UNSOLVABLE, message=H_2)
        self._count_call()
        return self.oracle.solve(removed)

    def _count_call(self) -> None:
        with self._lock:  # candidates are searched in threads
            self.calls += 1

    @staticmethod
    def _empty_plan_outcome(evidence: list[dict[str, Any]]) -> Outcome:
        """The goal holds at the start: the empty plan survives every removal (cost 0, proved)."""
        evidence.append({"removed": [], "status": SOLVED, "cost": 0, "by": "initial state"})
        return Outcome(frozenset(), 0.0, True, 0.0, 0.0, evidence)

    def best_removal(self, k: int, start: Outcome | None = None) -> Outcome:
        """Maximize the optimal plan cost over unit sets of cost <= k (keep=solvable: finite costs only).

        `start`, a proved finite answer for a smaller budget, is where the search begins: the optimum
        never falls as the budget grows (the frontier asks budget after budget)."""
        evidence: list[dict[str, Any]] = []
        if self.goal_initially:
            return self._empty_plan_outcome(evidence)
        keep = self.model.keep_solvable
        landmark = None if keep else self._relaxed_landmark(k, f"exact k={k}")
        if landmark is not None:
            evidence.append(self._landmark_evidence(landmark))
            return Outcome(landmark, None, True, math.inf, math.inf, evidence, unsolvable=True)
        if self.base.unsolvable:
            return Outcome(frozenset(), None, True, math.inf, math.inf, evidence, unsolvable=True)
        if not self.base.solved:
            return Outcome(frozenset(), None, False, evidence=evidence, failure=self.base.status)
        best, best_cost = frozenset(), float(self.base.cost)
        if start is not None and start.proved and not start.unsolvable and start.cost is not None \
                and self.model.cost_of(start.removed) <= k and start.cost > best_cost:
            best, best_cost = start.removed, float(start.cost)
        self._probing = True
        self._status = lambda: (f"exact k={k}: {self._figures()}, "
                                f"best cost {best_cost:g} (unattacked {self.base.cost:g})")

        def cheaper() -> list[frozenset[int]]:
            return self._unit_sets(plan for plan, cost in self.pool.items() if cost <= best_cost)

        while True:
            candidates = self._candidates(cheaper, k, best_cost, evidence)
            if not candidates:
                return Outcome(best, best_cost, True, best_cost, best_cost, evidence)
            if not keep:  # padding could make the task unsolvable, which keep=solvable forbids
                plans = cheaper()
                candidates = list(dict.fromkeys(self._padded(c, k, plans) for c in candidates))
            failure = None
            for candidate, result in zip(candidates, self._solve_all(candidates, evidence)):
                if result.unsolvable and keep:
                    self.nogoods.append(candidate)  # no plan: neither this set nor any superset
                elif result.unsolvable:
                    return Outcome(candidate, None, True, math.inf, math.inf, evidence, unsolvable=True)
                elif not result.solved:
                    failure = failure or result.status
                elif result.cost > best_cost:
                    best, best_cost = candidate, float(result.cost)
                else:
                    self.refuted += 1
            if failure is not None:
                return Outcome(best, best_cost, False, best_cost, None, evidence, failure=failure)

    def _probe(self, removed: frozenset[int], best_cost: float, evidence: list[dict[str, Any]]) -> bool:
        """Is there a plan no dearer than `best_cost` (inf: any plan) avoiding the union of many candidates?

        One bounded search (plans cheaper than best_cost + 1) that, when it succeeds, refutes all
        those candidates at once; its plan is a plan of the task, so the pool stays sound. The
        answer says nothing about removing the union, which may exceed k: it is never a result."""
        if not self.relaxed.goal_reachable(removed):
            return False
        # Exhausting the f <= best_cost plateau can take far longer than finding a plan on it:
        # a probe gets a few times the unattacked search's time, then probing stops.
        cap = PROBE_TIME_FACTOR * self.base.time_s + PROBE_TIME_MIN_S
        bound = None if math.isinf(best_cost) else best_cost + 1
        result = self.oracle.solve(removed, bound=bound, time_limit=cap)
        if result.status == TIMEOUT and self.oracle.portfolio and not self._raced_again:  # planner=auto (portfolio.py)
            self._raced_again = True
            result = race_again(self.oracle, removed, bound, cap, result)
        self.calls += 1
        evidence.append({"removed": sorted(removed), "status": result.status, "cost": result.cost,
                         "by": "fd (probe)" if bound is None else f"fd (probe, bound {bound:g})"})
        if result.status != SOLVED:
            return False
        key = frozenset(result.plan)
        self.pool[key] = min(result.cost, self.pool.get(key, math.inf))
        return True

    def _padded(self, candidate: frozenset[int], k: int, plans: list[frozenset[int]]) -> frozenset[int]:
        """Fill a hitting set up to the budget k with the units most frequent in the pooled plans.

        Removing more never lowers the optimal cost, so the padded set is at least as good a test as
        the minimal one, and it often answers in one planner call what would take several.
        """
        spent = self.model.cost_of(candidate)
        frequency = Counter(unit for plan in plans for unit in plan if unit not in candidate)
        padded = set(candidate)
        for unit, _ in sorted(frequency.items(), key=lambda item: (-item[1], item[0])):
            if spent + self.model.costs[unit] <= k:
                padded.add(unit)
                spent += self.model.costs[unit]
        return frozenset(padded)

    def fewest_to_unsolvable(self, limit: int) -> Outcome:
        """A smallest removal set (size <= limit) after which no plan exists."""
        evidence: list[dict[str, Any]] = []
        if self.goal_initially:
            return self._empty_plan_outcome(evidence)
        landmark = self._relaxed_landmark(limit, f"min-unsolvable k={limit}")
        if landmark is not None and not landmark:
            return Outcome(landmark, None, True, evidence=evidence, unsolvable=True)
        if self.base.unsolvable:
            return Outcome(frozenset(), None, True, evidence=evidence, unsolvable=True)
        if not self.base.solved:
            return Outcome(frozenset(), None, False, evidence=evidence, failure=self.base.status)
        # Budgets below the cheapest relaxed landmark need the planner; at its cost it is the answer.
        searched = limit if landmark is None else self.model.cost_of(landmark) - 1
        self._probing = True
        size = 1
        known = f"a relaxed landmark of size {len(landmark)}" if landmark is not None \
            else f"no relaxed landmark of size <= {limit}"
        self._status = lambda: (f"min-unsolvable k={limit}: {self._figures()}, "
                                f"searching size {size}, {known}")
        for size in range(1, searched + 1):
            while True:
                candidates = self._candidates(lambda: self._unit_sets(self.pool), size, math.inf, evidence)
                if not candidates:
                    break
                results = self._solve_all(candidates, evidence)
                for candidate, result in zip(candidates, results):
                    if result.unsolvable:
                        return Outcome(candidate, None, True, evidence=evidence, unsolvable=True)
                for result in results:
                    if not result.solved:
                        return Outcome(frozenset(), None, False, evidence=evidence, failure=result.status)
                self.refuted += len(results)
        if landmark is not None:
            evidence.append(self._landmark_evidence(landmark))
            return Outcome(landmark, None, True, evidence=evidence, unsolvable=True)
        # Proved: no set of size <= limit hits every plan.
        return Outcome(frozenset(), self.base.cost, True, evidence=evidence)
