"""Pure aggregations over parsed (and derived) runs, for our reports.

Only attacked runs (k > 0) of tasks the unattacked agent solves count (``base_solved``). Outcomes are kept
apart: raised cost, proved unsolvable (exit 10/11), gave up (time, memory, incomplete search), error.
An attack is a method under a threat model: ``window``, or ``window [keep=solvable]`` (see ``attack_name``).
"""

from __future__ import annotations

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
