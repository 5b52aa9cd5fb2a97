"""The table's windows along a plan: which steps of a predicted plan end in a window the table counts.

A window ends at a step: the plan's last n-1 operators up to and including it (fewer near the
start) and the states between them. Both plan-guided selections (select=plan and select=damage)
slide the table over the adversary's guess of the agent's plan this way.
"""

from __future__ import annotations

from typing import Sequence

from .canonical import window_from_trace
from .table import TableEntry, WindowTable
from .task_search import trace
from .task_view import TaskView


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
