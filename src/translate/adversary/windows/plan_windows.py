"""The table's windows along a plan: which steps of a predicted plan end in a window the table counts.

A window ends at a step: the plan's last n-1 operators up to and including it (fewer near the
start) and the states between them. Both plan-guided selections (select=plan and select=damage)
slide the table over the adversary's guess of the agent's plan this way; the search-time ones
(select=first and rank) test each generated successor with `search_matcher`.
"""

from __future__ import annotations

from typing import Callable, Sequence

from .canonical import window_from_trace
from .table import TableEntry, WindowTable
from .task_search import Search, trace
from .task_view import State, TaskView


def matches_along(view: TaskView, table: WindowTable, plan: Sequence[int]) -> list[tuple[int, int, TableEntry]]:
    """(step, operator, table entry) for each step of `plan` whose window the table holds, in plan order."""
    if not table.entries or not plan:
        return []
    size = table.window_size
    schema_of = [schema for schema, _ in view.schemas]
    states = trace(view, plan)
    found = []
    for step, op in enumerate(plan):
        first = max(0, step - (size - 2))
        ops = plan[first: step + 1]
        if tuple(schema_of[o] for o in ops) not in table.schema_sequences:
            continue
        entry = table.match(window_from_trace(view, states[first: step + 2], ops))
        if entry is not None:
            found.append((step, op, entry))
    return found


def search_matcher(view: TaskView, table: WindowTable) -> Callable[[Search, int, int, State], TableEntry | None]:
    """During a search, the table entry of the window ending in a generated successor, or None: the
    parent chain's last n-1 states, the successor, and the operators between them (Algorithm 2's test)."""
    size = table.window_size
    schema_of = [schema for schema, _ in view.schemas]
    sequences = table.schema_sequences

    def match(search: Search, parent: int, op: int, child: State) -> TableEntry | None:
        nodes = search.chain(parent, size - 1)
        ops = [search.op[node] for node in nodes[1:]]
        ops.append(op)
        if tuple(schema_of[o] for o in ops) not in sequences:
            return None
        return table.match(window_from_trace(view, [search.states[node] for node in nodes] + [child], ops))
    return match
