"""Find the plan operator whose removal hurts most: the step shared by bruteforce and table building.

Candidates are the operators of the current plan, scored by the cost of re-planning without
each (unsolvable = infinite), ties broken by plan order. Two exact shortcuts avoid planner
calls without changing the answer:
- a candidate whose removal cuts the goal off in the delete relaxation is unsolvable, found
  in-process; candidates after the first such one cannot win;
- with an optimal planner, any known plan avoiding a candidate bounds its re-planning cost
  from above, so a candidate whose bound cannot beat the best so far is skipped.
Calls run in parallel batches of `jobs`, in plan order, so the result does not depend on timing.
After each batch an optional `on_batch` hook sees the scan so far (for progress lines).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import AbstractSet, Callable, Sequence

from ..oracle.fd_search import UNSOLVABLE, PlanResult
from .reachability import RelaxedTask


@dataclass
class Scan:
    best: int | None
    result: PlanResult | None
    planner_calls: int = 0
    skipped_by_relaxation: int = 0
    skipped_by_bound: int = 0
    unknown: int = 0
    candidates: int = 0  # distinct plan operators to score
    scanned: int = 0  # of them: scored by a call, or skipped by the bound, so far

    def best_text(self) -> str:
        """The most damaging re-planning answer so far, for a log line."""
        if self.result is None:
            return "none yet"
        return "unsolvable" if self.result.unsolvable else f"cost {self.result.cost:g}"


def cheapest_avoiding(known_plans: Sequence[tuple[float, frozenset[int]]], removed: AbstractSet[int]) -> float:
    """The cheapest known plan (cost, operators) that uses none of `removed`: an upper bound on the
    optimum without them (inf: none known)."""
    return min((cost for cost, ops in known_plans if ops.isdisjoint(removed)), default=math.inf)


def _value(result: PlanResult) -> float | None:
    if result.unsolvable:
        return math.inf
    return result.cost if result.solved else None


def first_relaxed_cut(candidates: Sequence[int], removed: AbstractSet[int], relaxed: RelaxedTask | None) -> int | None:
    """The position of the first candidate whose removal (beside `removed`) cuts the goal off in the
    delete relaxation: the scan plans only the candidates before it (None: no such candidate)."""
    if relaxed is None:
        return None
    return next((position for position, op in enumerate(candidates)
                 if not relaxed.goal_reachable(frozenset(removed) | {op})), None)


def most_damaging(plan: Sequence[int], removed: AbstractSet[int], base: PlanResult,
                  solve_many: Callable[[list[frozenset[int]]], list[PlanResult]], jobs: int,
                  relaxed: RelaxedTask | None = None, optimal: bool = False,
                  on_batch: Callable[[Scan], None] | None = None) -> Scan:
    """The most damaging operator of `plan` given the already `removed` set."""
    candidates = list(dict.fromkeys(plan))
    removed = frozenset(removed)
    position = first_relaxed_cut(candidates, removed, relaxed)
    scan_cut = candidates if position is None else candidates[:position]
    cut_result = PlanResult(UNSOLVABLE, message="h^max infinite")
    known_plans: list[tuple[float, frozenset[int]]] = [(base.cost, frozenset(base.plan))]
    scan = Scan(None, None, skipped_by_relaxation=len(candidates) - len(scan_cut) - (position is not None),
                candidates=len(candidates))
    best_value = -math.inf
    queue = list(scan_cut)
    while queue:
        batch: list[int] = []
        while queue and len(batch) < max(1, jobs):
            op = queue.pop(0)
            if optimal:
                if cheapest_avoiding(known_plans, {op}) <= best_value:
                    scan.skipped_by_bound += 1
                    scan.scanned += 1
                    continue
            batch.append(op)
        if not batch:
            break
        results = solve_many([removed | {op} for op in batch])
        scan.planner_calls += len(batch)
        scan.scanned += len(batch)
        for op, result in zip(batch, results):
            value = _value(result)
            if value is None:
                scan.unknown += 1
                continue
            if result.solved:
                known_plans.append((result.cost, frozenset(result.plan)))
            if value > best_value:
                best_value, scan.best, scan.result = value, op, result
        if on_batch is not None:
            on_batch(scan)
        if math.isinf(best_value):
            return scan
    if position is not None:
        scan.best, scan.result = candidates[position], cut_result
    return scan
