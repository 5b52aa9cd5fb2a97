"""One task's questions, answered in one process: "the cheapest plan avoiding these operators, below a bound".

A one-shot call (`__main__`) asks one; the server (serve.py) asks many and keeps the encoding and the
whole task's goal distances between them. Either way the first question finds no stored distances and
computes them (distances.py); the later ones are A* searches (astar.py), or bidirectional searches where
the distances take too long.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import AbstractSet, Callable, TypeVar

from ....errors import code
from .astar import AStar
from .distances import BACKWARD_S, DistanceStore, Layers, exhaust
from .encoding import Encoding, out_of_memory
from .sas_text import Task, Unsupported, read
from .search import OutOfTime, Search

T = TypeVar("T")


@dataclass
class Answer:
    """What FD's search binary would have said: its exit code, its last log line, and an error line."""

    code: int
    message: str = ""
    error: str = ""


class Questions:
    """The encoding of one whole task, and its goal distances once known (None: they take too long)."""

    def __init__(self, task: Task, layers_dir: Path | None,
                 log: Callable[[str], None] = lambda line: None) -> None:
        self.task = task
        self.encoding = Encoding(task)
        self.store = DistanceStore(layers_dir, self.encoding) if layers_dir else None
        self.log = log  # each log line as it comes (a caller that is killed still showed its f-layers)
        self._layers: Layers | None | bool = False  # False: not looked up yet

    def answer(self, removed: AbstractSet[int], bound: float, plan_file: Path) -> Answer:
        """The cheapest plan avoiding `removed`, cheaper than `bound`, written to `plan_file` as FD would.
        Each new lower bound goes to the log as an "f = N" line, as FD's searches print them."""
        start = time.monotonic()

        def report(lower: float) -> None:
            self.log(f"[t={time.monotonic() - start:.3f}s] f = {lower:g}")

        try:
            outcome = _or_out_of_memory(lambda: self._search(removed, bound, report).run())
        except OutOfTime:  # the distances, if they were being computed, are looked for again next time
            return Answer(code("SEARCH_OUT_OF_TIME"), "Time limit reached. Abort search.")
        if isinstance(outcome, Answer):
            return outcome
        if outcome.cost == math.inf:
            if outcome.proved_unsolvable:
                return Answer(code("SEARCH_UNSOLVABLE"), "Completely explored state space -- no solution!")
            return Answer(code("SEARCH_UNSOLVABLE_WITHIN_BOUND"), f"No solution cheaper than the bound {bound:g}")
        names = [self.task.operators[index].name for index in outcome.plan]
        plan_file.write_text("".join(f"({name})\n" for name in names) + f"; cost = {outcome.cost:g} (general cost)\n")
        return Answer(code("SUCCESS"), f"Solution found! Plan length: {len(names)}, cost {outcome.cost:g}")

    def _search(self, removed: AbstractSet[int], bound: float, report: Callable[[float], None]) -> AStar | Search:
        """An A* over the distances if they are known or can be had now, else a bidirectional search."""
        if self.store is not None and self._layers is False:
            self._layers = self.store.stored()
        search = None
        if self.store is not None and self._layers is False:  # the first call: the distances for every call
            whole = not removed and bound == math.inf
            search = Search(self.encoding, report=report if whole else lambda lower: None)
            try:
                self._layers = exhaust(search, BACKWARD_S)
            except (MemoryError, ValueError):  # the node limit or CUDD's cap: the call fails as it would have
                self.store.save(None)
                self._layers = None
                raise
            self.store.save(self._layers)
            if not whole:
                search = None
        if isinstance(self._layers, list):
            return AStar(self.encoding, self._layers, removed, bound=bound, report=report)
        return search or Search(self.encoding, removed, bound=bound, report=report)


def load(text: str, layers_dir: Path | None, log: Callable[[str], None] = lambda line: None) -> Questions | Answer:
    """The questions on the task `text`, or the answer each would get (unreadable, unsupported, too large)."""
    try:
        task = read(text)
    except Unsupported as why:
        return Answer(code("SEARCH_UNSUPPORTED"), error=f"symbolic: unsupported: {why}")
    except (ValueError, StopIteration, IndexError) as why:
        return Answer(code("SEARCH_INPUT_ERROR"), error=f"symbolic: cannot read the SAS task: {why}")
    return _or_out_of_memory(lambda: Questions(task, layers_dir, log))


def _or_out_of_memory(call: Callable[[], T]) -> T | Answer:
    """`call()`, or FD's out-of-memory answer where the BDDs outgrew the node limit or CUDD's memory cap."""
    try:
        return call()
    except MemoryError:
        return Answer(code("SEARCH_OUT_OF_MEMORY"), error="symbolic: out of memory")
    except ValueError as why:
        if not out_of_memory(why):
            raise
        return Answer(code("SEARCH_OUT_OF_MEMORY"), error="symbolic: out of memory (CUDD's cap)")
