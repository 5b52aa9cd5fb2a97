"""A SAS task as BDDs: each variable in binary, each operator as precondition, effect and the bits it writes.

No transition relation over primed copies: an operator's image of a set S is
(exists written bits. S and pre) and post, and its preimage (exists written bits. S and post) and pre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, AbstractSet

from dd import cudd

from .sas_text import Task


@dataclass(frozen=True)
class SymbolicOperator:
    index: int  # in the SAS task
    pre: Any  # BDD
    post: Any  # BDD
    written: tuple[str, ...]  # the bits of the variables it writes
    cost: int


class Encoding:
    """The task's initial state, goal, operators and valid states (each value in range, no mutex
    broken: the backward search would otherwise wander through states no forward step can make)."""

    def __init__(self, task: Task) -> None:
        self.bdd = cudd.BDD()
        # The translator's variable order (causal graph) as is: CUDD's dynamic reordering made floortile
        # p01-4-3-2 take 15 s instead of 4.4 s.
        self.bdd.configure(reordering=False)
        # A variable no operator writes keeps its initial value: it gets no bits, and the conditions on it
        # are decided now. Compiled Stackelberg tasks have one such variable per removable action
        # (enabled_A), which the backward search would otherwise carry in every layer.
        written = {var for op in task.operators for var, _ in op.eff}
        init = self._init = task.init
        self.static = {var for var in range(len(task.ranges)) if var not in written}
        self.bits = [[] if var in self.static else
                     [f"v{var}_{bit}" for bit in range(max(1, math.ceil(math.log2(size))))]
                     for var, size in enumerate(task.ranges)]
        self.bdd.declare(*[name for bits in self.bits for name in bits])
        self.all_bits = {name for bits in self.bits for name in bits}
        self._facts: dict[tuple[int, int], Any] = {}
        self.init = self.conjunction(enumerate(init))
        self.goal = self.conjunction(task.goal)
        self.operators = [SymbolicOperator(index, self.conjunction(op.pre), self.conjunction(op.eff),
                                           tuple(bit for var, _ in op.eff for bit in self.bits[var]), op.cost)
                          for index, op in enumerate(task.operators)
                          if all(init[var] == value for var, value in op.pre if var in self.static)]
        valid = self.bdd.true
        for var, size in enumerate(task.ranges):
            if var not in self.static and size < 2 ** len(self.bits[var]):
                in_range = self.bdd.false
                for value in range(size):
                    in_range |= self.fact(var, value)
                valid &= in_range
        for group in task.mutexes:
            facts = [self.fact(var, value) for var, value in group if var not in self.static]
            if any(var in self.static and init[var] == value for var, value in group):
                for fact in facts:  # a true static fact of the group: the others are false
                    valid &= ~fact
                continue
            for first in range(len(facts)):
                for second in range(first + 1, len(facts)):
                    valid &= ~(facts[first] & facts[second])
        self.valid = valid
        self.goal &= valid

    def fact(self, var: int, value: int) -> Any:
        key = (var, value)
        if key not in self._facts:
            literal = self.bdd.true
            for bit, name in enumerate(self.bits[var]):
                literal &= self.bdd.var(name) if (value >> bit) & 1 else ~self.bdd.var(name)
            self._facts[key] = literal
        return self._facts[key]

    def conjunction(self, facts) -> Any:
        """The facts as a BDD; a static variable's fact is true or false as the initial state says."""
        result = self.bdd.true
        for var, value in facts:
            if var in self.static:
                if self._init[var] != value:
                    return self.bdd.false
                continue
            result &= self.fact(var, value)
        return result

    def kept(self, removed: AbstractSet[int]) -> list[SymbolicOperator]:
        return [op for op in self.operators if op.index not in removed]

    def image(self, states: Any, op: SymbolicOperator) -> Any:
        return cudd.and_exists(states, op.pre, op.written) & op.post

    def preimage(self, states: Any, op: SymbolicOperator) -> Any:
        return cudd.and_exists(states, op.post, op.written) & op.pre

    def one_state(self, states: Any) -> Any:
        """A single state of a nonempty set, as a BDD."""
        return self.bdd.cube(self.bdd.pick(states, care_vars=self.all_bits))
