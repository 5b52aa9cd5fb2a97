"""Pure aggregations over parsed (and derived) runs, for our reports.

Only attacked runs (k > 0) of tasks the unattacked agent solves count (``base_solved``). Outcomes are kept
apart: raised cost, proved unsolvable (exit 10/11), gave up (time, memory, incomplete search), error.
An attack is a method under a threat model: ``window``, or ``window [keep=solvable]`` (see ``attack_name``).
``robustness`` and ``ranking`` are ``planner_robustness.py``'s: each planner on attacked tasks against itself on
the originals.
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass, field
from statistics import mean
from typing import Iterable


@dataclass
class Cell:
    """Outcomes of the attacked runs of one (method, domain, k)."""

    tasks: int = 0
    raised: int = 0  # solved with a higher cost
    unsolvable: int = 0  # proved unsolvable
    gave_up: int = 0
    errors: int = 0
    increases: list[float] = field(default_factory=list)  # cost increase of the solved runs

    @property
    def success(self) -> int:
        return self.raised + self.unsolvable

    @property
    def success_rate(self) -> float | None:
        return 100.0 * self.success / self.tasks if self.tasks else None

    @property
    def unsolvable_share(self) -> float | None:
        return 100.0 * self.unsolvable / self.tasks if self.tasks else None

    @property
    def mean_increase(self) -> float | None:
        return mean(self.increases) if self.increases else None


def attack_name(run: dict) -> str:
    """The method, with its threat model in brackets unless that is none (runs of older grids have none)."""
    method, threat = run.get("adv_method") or "?", run.get("adv_threat") or "none"
    return method if threat == "none" else f"{method} [{threat}]"


def attack_parts(runs: Iterable[dict]) -> dict[str, tuple[str, str]]:
    """Attack name -> (method, threat model) of the attacked runs."""
    return {attack_name(r): (r.get("adv_method") or "?", r.get("adv_threat") or "none") for r in attacked(runs)}


def attacked(runs: Iterable[dict]) -> list[dict]:
    """Attacked runs of tasks the unattacked agent solves."""
    return [r for r in runs if (r.get("adv_k") or 0) > 0 and r.get("base_solved") == 1]


def cells(runs: Iterable[dict]) -> dict[tuple[str, str, int], Cell]:
    """(attack, domain, k) -> Cell."""
    table: dict[tuple[str, str, int], Cell] = defaultdict(Cell)
    for run in attacked(runs):
        cell = table[(attack_name(run), run["domain"], run["adv_k"])]
        cell.tasks += 1
        outcome = run.get("adv_outcome")
        if outcome == "solved":
            cell.increases.append(run.get("cost_increase", 0))
            cell.raised += int(run.get("cost_increase", 0) > 0)
        elif outcome == "unsolvable":
            cell.unsolvable += 1
        elif outcome == "gave-up":
            cell.gave_up += 1
        else:
            cell.errors += 1
    return dict(table)


def methods_domains_budgets(table: dict) -> tuple[list[str], list[str], list[int]]:
    keys = list(table)
    return (sorted({m for m, _, _ in keys}), sorted({d for _, d, _ in keys}), sorted({k for _, _, k in keys}))


def success_any_budget(runs: Iterable[dict], k_max: int) -> dict[tuple[str, str], tuple[int, int]]:
    """(attack, domain) -> (tasks attacked successfully with some k <= k_max, tasks)."""
    per_task: dict[tuple[str, str], dict[str, bool]] = defaultdict(dict)
    for run in attacked(runs):
        if run["adv_k"] > k_max:
            continue
        key = (attack_name(run), run["domain"])
        task = per_task[key]
        task[run["problem"]] = task.get(run["problem"], False) or bool(run.get("adv_success"))
    return {key: (sum(t.values()), len(t)) for key, t in per_task.items()}


def budget_at_most(table: dict, method: str, domain: str, k_max: int) -> Cell | None:
    """The cell of the largest budget <= k_max that was run."""
    ks = [k for m, d, k in table if m == method and d == domain and k <= k_max]
    return table[(method, domain, max(ks))] if ks else None


def validation_counts(runs: Iterable[dict]) -> dict[str, int]:
    """Validation status -> number of runs that found a plan (attacked and unattacked)."""
    counts: dict[str, int] = defaultdict(int)
    for run in runs:
        if run.get("cost") is not None or run.get("val_status") not in (None, "no-plan"):
            counts[run.get("val_status") or "missing"] += 1
    return dict(counts)


def invalid_plans(runs: Iterable[dict]) -> list[dict]:
    return [r for r in runs if r.get("invalid_plan") == 1 or r.get("val_uses_removed", 0) > 0]


#: planner_robustness: times below this (s) count as this in a time ratio (FD prints two decimals).
TIME_FLOOR_S = 0.01


@dataclass
class Robustness:
    """One planner on one budget's attacked tasks, beside itself on the original tasks (k = 0)."""

    planner: str
    k: int
    tasks: int = 0  # attacked tasks that have an original run of the planner
    base_solved: int = 0  # originals solved with a plan the validator did not reject
    solved: int = 0  # attacked tasks solved likewise
    certified: int = 0  # attacked tasks the suite's manifest certifies unsolvable
    proved_certified: int = 0  # the planner proved a certified task unsolvable: correct
    proved_other: int = 0  # it proved unsolvable a task without a certificate
    unsolvable_refuted: int = 0  # it said unsolvable, yet some planner's valid plan exists
    certificate_refuted: int = 0  # a valid plan of a task certified unsolvable
    gave_up: int = 0
    errors: int = 0
    invalid: int = 0  # plans the validator rejected (original or attacked task)
    cost_ratios: list[float] = field(default_factory=list)  # attacked / original cost, both solved
    time_ratios: list[float] = field(default_factory=list)  # attacked / original time, both solved

    def _share(self, count: int) -> float | None:
        return 100.0 * count / self.base_solved if self.base_solved else None

    @property
    def coverage_kept(self) -> float | None:
        """Attacked coverage / original coverage, in %."""
        return self._share(self.solved)

    @property
    def answers_kept(self) -> float | None:
        """(Attacked tasks solved + certified ones proved unsolvable) / original coverage, in %."""
        return self._share(self.solved + self.proved_certified)

    @property
    def mean_cost_ratio(self) -> float | None:
        return mean(self.cost_ratios) if self.cost_ratios else None

    @property
    def mean_time_ratio(self) -> float | None:
        return mean(self.time_ratios) if self.time_ratios else None

    def as_dict(self) -> dict:
        data = {k: v for k, v in vars(self).items() if k not in ("cost_ratios", "time_ratios")}
        return {**data, "coverage_kept": self.coverage_kept, "answers_kept": self.answers_kept,
                "mean_cost_ratio": self.mean_cost_ratio, "mean_time_ratio": self.mean_time_ratio,
                "cost_ratio_tasks": len(self.cost_ratios)}


def valid_solution(run: dict) -> bool:
    """Solved with a cost, and the validator did not reject the plan."""
    return run.get("adv_outcome") == "solved" and run.get("cost") is not None and run.get("invalid_plan") != 1


def _ratio(value: float, base: float) -> float | None:
    """value / base; for base 0 (the goal holds at the start) 1 if value is 0 too, else no ratio."""
    if base > 0:
        return value / base
    return 1.0 if value == 0 else None


def robustness(runs: Iterable[dict]) -> list[Robustness]:
    """Per (planner, k > 0): its attacked runs against its own k = 0 runs of the same tasks (``agent`` names the
    planner). Ratios over the tasks solved at both; unsolvable claims checked against every planner's plans."""
    runs = list(runs)
    base = {(r.get("agent"), r["domain"], r["problem"]): r for r in runs if r.get("adv_k") == 0}
    has_plan = {(r["adv_k"], r["domain"], r["problem"]) for r in runs if valid_solution(r) and r.get("adv_k")}
    table: dict[tuple[str, int], Robustness] = {}
    for run in sorted((r for r in runs if (r.get("adv_k") or 0) > 0), key=lambda r: r["id"]):
        original = base.get((run.get("agent"), run["domain"], run["problem"]))
        if original is None:
            continue
        key = (run.get("agent"), run["adv_k"])
        row = table.setdefault(key, Robustness(*key))
        row.tasks += 1
        certified = bool(run.get("certified_unsolvable"))
        row.certified += certified
        row.invalid += (run.get("invalid_plan") == 1) + (original.get("invalid_plan") == 1)
        solved, base_solved = valid_solution(run), valid_solution(original)
        row.base_solved += base_solved
        outcome = run.get("adv_outcome")
        if solved:
            row.solved += 1
            row.certificate_refuted += certified
        elif outcome == "unsolvable":
            row.proved_certified += certified
            row.proved_other += not certified
            row.unsolvable_refuted += (run["adv_k"], run["domain"], run["problem"]) in has_plan
        elif outcome == "gave-up":
            row.gave_up += 1
        elif outcome != "solved":  # a rejected plan is counted as invalid, not as an error
            row.errors += 1
        if solved and base_solved:
            cost = _ratio(run["cost"], original["cost"])
            if cost is not None:
                row.cost_ratios.append(cost)
            times = [r.get("planner_time") for r in (run, original)]
            if None not in times:
                row.time_ratios.append(max(times[0], TIME_FLOOR_S) / max(times[1], TIME_FLOOR_S))
    return sorted(table.values(), key=lambda row: (row.k, row.planner))


def ranking(rows: Iterable[Robustness]) -> dict[int, list[str]]:
    """Budget -> planners, most robust first: answers kept, coverage kept (both higher is better), then the
    mean cost ratio and the mean time ratio (lower is better); a missing figure ranks last."""
    def key(row: Robustness) -> tuple:
        higher = [-(-1.0 if v is None else v) for v in (row.answers_kept, row.coverage_kept)]
        lower = [math.inf if v is None else v for v in (row.mean_cost_ratio, row.mean_time_ratio)]
        return (*higher, *lower, row.planner)

    order: dict[int, list[str]] = {}
    for row in sorted(rows, key=key):
        order.setdefault(row.k, []).append(row.planner)
    return dict(sorted(order.items()))
