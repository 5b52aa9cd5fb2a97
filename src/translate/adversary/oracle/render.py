"""Render a SAS task minus some operators as FD input text, fast.

Each operator is rendered once; a modified task is the shared header, the surviving
operators' texts and the shared axiom section, joined. This is what lets the oracle
stream hundreds of modified tasks to FD's search binary without re-translating. The header
is kept split around its initial-state section, so the online execution loop can re-plan from
the state the agent stands in at no extra rendering cost.
"""

from __future__ import annotations

import copy
import io
from typing import AbstractSet, Sequence

from fast_downward.translate.sas_tasks import SASTask


def _render(writer) -> str:
    stream = io.StringIO()
    writer(stream)
    return stream.getvalue()


def _write_axioms(task: SASTask, stream: io.StringIO) -> None:
    print(len(task.axioms), file=stream)
    for axiom in task.axioms:
        axiom.output(stream)


class SASText:
    """The text of a SAS task, split into header, per-operator texts and the axiom section."""

    def __init__(self, task: SASTask) -> None:
        axioms = _render(lambda stream: _write_axioms(task, stream))
        skeleton = copy.copy(task)
        skeleton.operators = []
        full = _render(skeleton.output)
        operators_count_line = "0\n"
        assert full.endswith(operators_count_line + axioms)
        self.header = full[: len(full) - len(operators_count_line) - len(axioms)]
        begin, end = self.header.index("begin_state\n"), self.header.index("end_state\n")
        self._before_state, self._after_state = self.header[:begin], self.header[end + len("end_state\n"):]
        self.variables = len(task.variables.ranges)
        self.axioms = axioms
        self.operators = [_render(op.output) for op in task.operators]

    def render(self, removed: AbstractSet[int] = frozenset(), initial: Sequence[int] | None = None) -> str:
        """The task without `removed`, from `initial` (one value per variable) instead of its own."""
        kept = [text for index, text in enumerate(self.operators) if index not in removed]
        header = self.header
        if initial is not None:
            assert len(initial) == self.variables, (len(initial), self.variables)
            state = "".join(f"{value}\n" for value in initial)
            header = f"{self._before_state}begin_state\n{state}end_state\n{self._after_state}"
        return "".join([header, f"{len(kept)}\n", *kept, self.axioms])
