"""select=rank: every window match of the adversary's search is a candidate; the k that hurt most go.

Algorithm 2 removes matches in the order the search meets them. On hiking, against the paper's
agent (cut=none, k=4), those first matches were mostly operators with an equally good alternative,
and the agent's cost rose on 3 of 8 tasks (lowered on 5). Here the search only collects the units
its matches name (it removes nothing, so it runs to the goal, to `stall=` expansions after the last
new candidate, or to its limits), and then chooses greedily: the candidate whose removal, with
those already chosen, raises h^FF of the initial state most (C++, milliseconds; an infinite value is
a relaxed dead end: the task is then unsolvable, or under keep=solvable the candidate is passed
over), ties broken by the table count and then by the order the search met them. No planner call.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..core.method import AttackContext, AttackResult, removals_of_units
from ..windows.estimate import RelaxedEstimate
from ..windows.plan_windows import search_matcher
from ..windows.table import WindowTable
from ..windows.task_search import Search, SearchOutcome
from ..windows.task_view import TaskView


@dataclass
class Candidate:
    """A unit some window match named: the highest count of those windows, and when it was first met."""

    unit: int
    count: int
    order: int


def collect(context: AttackContext, table: WindowTable, view: TaskView, search: Search,
            stall: int, cap: int) -> tuple[SearchOutcome, list[Candidate]]:
    """Run `search` (its hook set here), collecting the units the matches name; a new candidate gives
    the search `stall` more expansions (0: no such limit)."""
    model, match = context.model, search_matcher(view, table)
    found: dict[int, Candidate] = {}

    def on_generate(search: Search, parent: int, op: int, child) -> bool:
        entry = match(search, parent, op, child)
        if entry is None:
            return False
        for unit in model.by_operator.get(op, ()):
            known = found.get(unit)
            if known is None:
                found[unit] = Candidate(unit, entry.count, len(found))
                if stall:
                    search.max_expansions = min(cap, search.outcome.expansions + stall)
            elif entry.count > known.count:
                known.count = entry.count
        return False

    search.on_generate = on_generate if table.entries else None
    return search.run(), list(found.values())


def choose(context: AttackContext, view: TaskView, candidates: list[Candidate],
           result: AttackResult) -> list[int]:
    """The greedy choice above, within the budget; fills `result` (removals, units, unsolvable)."""
    model, estimate = context.model, RelaxedEstimate(view)
    chosen: list[int] = []
    spent = 0
    while True:
        removed = model.operators_of(chosen)
        affordable = set(model.affordable([c.unit for c in candidates if c.unit not in chosen], spent))
        scored = []
        for candidate in (c for c in candidates if c.unit in affordable):
            value = estimate.h_ff(view.init, removed | model.units[candidate.unit].operators)
            if math.isinf(value) and model.keep_solvable:
                continue
            scored.append((value, candidate.count, -candidate.order, candidate))
        if not scored:
            break
        value, _, _, best = max(scored, key=lambda s: s[:3])
        chosen.append(best.unit)
        spent += model.costs[best.unit]
        after = "unsolvable (relaxed dead end)" if math.isinf(value) else f"h^FF {value:g}"
        result.removals += removals_of_units(
            context, [best.unit], f"window match ranked by relaxed damage: {after} (count {best.count})")
        context.log(f"Adversary window (rank) removal {len(chosen)}: {model.units[best.unit].name} -> {after}")
        if math.isinf(value):
            result.attacked_unsolvable = True
            break
    if not model.is_plain:
        result.units = list(chosen)
    return chosen
