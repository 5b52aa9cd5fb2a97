"""h^2 reachability (Haslum & Geffner 2000): a goal pair no reachable state can hold proves "no plan".

Stronger than the delete relaxation (h^max) and still polynomial: it sees that two facts exclude
each other (a truck with fuel 0 cannot also be where it still has to drive). An exhausted optimal
search proves the same in minutes; FD's own `hm(m=2)` took 18 s on a nomystery task with 2325
operators, this fixpoint (C++ in src/search/h2_reachability.cc, Python when the library is missing)
a fraction of that. Safe only for tasks without conditional effects and axioms: `supported` says
whether it may be asked.
"""

from __future__ import annotations

import weakref
from array import array
from typing import AbstractSet

from fast_downward.translate.sas_tasks import SASTask

from ..core.operators import compile_operators
from ..windows.native_heuristics import compressed_rows, load


def supported(task: SASTask) -> bool:
    """Whether h^2 may be asked about the task: no axioms and no conditional effects."""
    return not task.axioms and not any(conditions for op in task.operators for _, _, _, conditions in op.pre_post)


def h2_native(task: SASTask) -> bool:
    """Whether H2Reachability(task) would answer in C++ (decided without building it)."""
    return supported(task) and load() is not None


class H2Reachability:
    """Asks "is the task without these operators an h^2 dead end?" on one task."""

    def __init__(self, task: SASTask, native: bool = True) -> None:
        operators = compile_operators(task)
        self.supported = supported(task)
        self.num_operators = len(operators)
        offsets, total = [], 0
        for size in task.variables.ranges:
            offsets.append(total)
            total += size
        self.var_of = [var for var, size in enumerate(task.variables.ranges) for _ in range(size)]
        self.pre = [[offsets[v] + d for v, d in op.pre] for op in operators]
        self.eff = [sorted({offsets[v] + d for v, d in op.effects}) for op in operators]
        self.init = [offsets[v] + d for v, d in enumerate(task.init.values)]
        self.goal = [offsets[v] + d for v, d in task.goal.pairs]
        self._lib = load() if native and self.supported else None
        self._handle = None
        if self._lib is not None:
            self._handle = self._create()

    def _create(self) -> int:
        pre_start, pre_facts = compressed_rows(self.pre)
        eff_start, eff_facts = compressed_rows(self.eff)
        arrays = [array("i", self.var_of), pre_start, pre_facts, eff_start, eff_facts,
                  array("i", self.init), array("i", self.goal)]
        self._arrays = arrays  # kept alive while the handle is
        p = [a.buffer_info()[0] for a in arrays]
        handle = self._lib.adv_h2_create(len(self.var_of), p[0], self.num_operators, p[1], p[2], p[3], p[4],
                                         len(self.init), p[5], len(self.goal), p[6])
        if not handle:
            raise MemoryError("adv_h2_create failed")
        weakref.finalize(self, self._lib.adv_h2_destroy, handle)
        return handle

    @property
    def native(self) -> bool:
        return self._handle is not None

    def dead_end(self, removed: AbstractSet[int] = frozenset()) -> bool:
        """True when h^2 proves the task without `removed` unsolvable (False: not proved, or unsupported)."""
        if not self.supported:
            return False
        alive = [op not in removed for op in range(self.num_operators)]
        if self._handle is not None:
            answer = self._lib.adv_h2_dead_end(self._handle, bytes(alive))
            if answer < 0:
                raise MemoryError("adv_h2_dead_end ran out of memory")
            return answer == 1
        return self._dead_end_python(alive)

    def _dead_end_python(self, alive: list[bool]) -> bool:
        """The same fixpoint as the C++ one, slower: pairs as frozensets of two facts (or one)."""
        reached = {frozenset((a, b)) for a in self.init for b in self.init}
        facts = range(len(self.var_of))
        changed = True
        while changed:
            changed = False
            for pre, eff, on in zip(self.pre, self.eff, alive):
                if not on or any(frozenset((p, q)) not in reached for p in pre for q in pre):
                    continue
                new = {frozenset((e, f)) for e in eff for f in eff}
                touched = {self.var_of[e] for e in eff}
                for g in facts:
                    if self.var_of[g] not in touched and frozenset((g,)) in reached \
                            and all(frozenset((g, p)) in reached for p in pre):
                        new |= {frozenset((g, e)) for e in eff}
                if not new <= reached:
                    reached |= new
                    changed = True
        return any(frozenset((a, b)) not in reached for a in self.goal for b in self.goal)
