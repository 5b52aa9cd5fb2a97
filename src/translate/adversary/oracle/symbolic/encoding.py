"""A SAS task as BDDs: each variable in binary, each bit beside its primed copy (the successor's value).

A layer's successors come from transition relations, the operators of one cost merged pairwise up to a size;
each relation mentions the primed copies of the bits it writes only. One relational product per relation
instead of one image per operator: a search of floortile p01-4-3-2 took 2.9 s of CPU instead of 4.9, hiking
ptesting-2-4-3 0.3 s instead of 1.2. Each operator is also kept as precondition, effect and the bits it
writes, for tracing the plan one state at a time: its image of a set S is (exists written bits. S and pre)
and post.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, AbstractSet, Callable, Sequence

from dd import cudd

from .sas_text import Task


@dataclass(frozen=True)
class SymbolicOperator:
    index: int  # in the SAS task
    pre: Any  # BDD
    post: Any  # BDD
    written: tuple[str, ...]  # the bits of the variables it writes
    cost: int


# CUDD's own memory cap: an operation that needs more fails (see `out_of_memory`). The live-node limit of
# the search is checked between relational products; one product on tetris p02-4 grew to 2.4 GB in 100 s.
CUDD_MEMORY_BYTES = 256 * 2 ** 20


def out_of_memory(error: ValueError) -> bool:
    """Is this dd's error for an operation CUDD gave up (NULL result: its memory cap)?"""
    return "NULL" in str(error)


# Nodes a merged transition relation may have; beyond it, relations stay apart (limits of 1k to 20k nodes
# made no difference beyond noise on floortile, hiking and data-network).
RELATION_NODES = 100_000
# Seconds spent merging at most: tetris p02-4 (2648 operators, 220 bits) took 69 s for all merges; what is
# not merged by then is used as it is.
MERGE_S = 1.0


@dataclass(frozen=True)
class Relation:
    """Operators of one cost as one transition relation: over the bits and the primed copies of the bits
    they write (the others keep their values, unmentioned)."""

    cost: int
    bdd: Any
    written: frozenset[str]
    size: int  # nodes
    ops: frozenset[int]  # the operators' indices in the SAS task


class Encoding:
    """The task's initial state, goal, operators and valid states (each value in range, no mutex
    broken: the backward search would otherwise wander through states no forward step can make)."""

    def __init__(self, task: Task) -> None:
        # CUDD grows its node table and cache while garbage is under `loose_up_to` nodes; collecting
        # sooner, from a small cache, kept floortile p01-4-3-2's search at 53 MB instead of 92 (and 10-25 %
        # faster): two searches side by side and the adversary beside them stay small.
        self.bdd = cudd.BDD(initial_cache_size=2 ** 16)
        # The translator's variable order (causal graph) as is: CUDD's dynamic reordering made floortile
        # p01-4-3-2 take 15 s instead of 4.4 s.
        self.bdd.configure(reordering=False, loose_up_to=50_000, max_memory=CUDD_MEMORY_BYTES)
        # A variable no operator writes keeps its initial value: it gets no bits, and the conditions on it
        # are decided now. Compiled Stackelberg tasks have one such variable per removable action
        # (enabled_A), which the backward search would otherwise carry in every layer.
        written = {var for op in task.operators for var, _ in op.eff}
        init = self._init = task.init
        self.static = {var for var in range(len(task.ranges)) if var not in written}
        self.bits = [[] if var in self.static else
                     [f"v{var}_{bit}" for bit in range(max(1, math.ceil(math.log2(size))))]
                     for var, size in enumerate(task.ranges)]
        names = [name for bits in self.bits for name in bits]
        self.bdd.declare(*[declared for name in names for declared in (name, _primed(name))])
        self.all_bits = set(names)
        self._prime = {name: _primed(name) for name in names}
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
        self._whole: list[Relation] | None = None  # the whole task's relations (relations_without)
        # each operator's effects, to find the operators that can have led to one state (may_reach)
        self._effects = {op.index: [(var, value) for var, value in task.operators[op.index].eff
                                    if var not in self.static] for op in self.operators}

    def static_value(self, var: int) -> int:
        """The value a variable no operator writes has throughout (its initial one)."""
        return self._init[var]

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

    def relations_without(self, removed: AbstractSet[int]) -> list[Relation]:
        """The relations of the operators not in `removed`: the whole task's (merged once, on first use) that
        hold none of them, and the rest of the others' operators merged again. Merging anew for each question
        took 1.1 s (MERGE_S) of each question on tetris p03-4 (compiled), 20 % of them on floortile p01-4-3-2."""
        if self._whole is None:
            self._whole = self.relations(self.operators)
        if not removed:
            return list(self._whole)
        kept, again = [], set()
        for relation in self._whole:
            if relation.ops.isdisjoint(removed):
                kept.append(relation)
            else:
                again |= relation.ops - removed
        return kept + self.relations([op for op in self.operators if op.index in again])

    def image(self, states: Any, op: SymbolicOperator) -> Any:
        return cudd.and_exists(states, op.pre, op.written) & op.post

    def preimage(self, states: Any, op: SymbolicOperator) -> Any:
        return cudd.and_exists(states, op.post, op.written) & op.pre

    def relations(self, ops: Sequence[SymbolicOperator], limit: int = RELATION_NODES) -> list[Relation]:
        """The operators' transition relations by cost, merged pairwise (a balanced tree) while a merge
        stays within `limit` nodes, for at most MERGE_S seconds."""
        by_cost: dict[int, list[Relation]] = {}
        for op in ops:
            post = self.bdd.let({name: self._prime[name] for name in op.written}, op.post)
            by_cost.setdefault(op.cost, []).append(_relation(op.cost, op.pre & post, frozenset(op.written),
                                                             frozenset({op.index})))
        deadline = time.perf_counter() + MERGE_S
        done = []
        for relations in by_cost.values():
            while len(relations) > 1:
                paired = [relations[-1]] if len(relations) % 2 else []
                for first, second in zip(relations[0:-1:2], relations[1::2]):
                    merge = first.size + second.size <= limit and time.perf_counter() < deadline
                    union = self._merge(first, second) if merge else None
                    if union is None or union.size > limit:
                        done += [first, second]
                    else:
                        paired.append(union)
                relations = paired
            done += relations
        return done

    def _merge(self, first: Relation, second: Relation) -> Relation:
        """One relation for both: each keeps the bits only the other writes."""
        written = first.written | second.written
        return _relation(first.cost, self._keep(first, written - first.written) |
                         self._keep(second, written - second.written), written, first.ops | second.ops)

    def _keep(self, relation: Relation, bits: AbstractSet[str]) -> Any:
        frame = relation.bdd
        for name in bits:
            frame &= self.bdd.apply("equiv", self.bdd.var(name), self.bdd.var(self._prime[name]))
        return frame

    def successors(self, states: Any, relation: Relation) -> Any:
        image = cudd.and_exists(states, relation.bdd, relation.written)
        return self.bdd.let({self._prime[name]: name for name in relation.written}, image)

    def predecessors(self, states: Any, relation: Relation) -> Any:
        primed = self.bdd.let({name: self._prime[name] for name in relation.written}, states)
        return cudd.and_exists(primed, relation.bdd, {self._prime[name] for name in relation.written})

    def may_reach(self, state: Any) -> Callable[[SymbolicOperator], bool]:
        """Whether an operator's effects hold in `state` (a single state): only such operators can have been
        the step into it. Decided on the state's values, without a BDD operation per operator."""
        bits = self.bdd.pick(state, care_vars=self.all_bits)
        values = {var: sum(1 << bit for bit, name in enumerate(names) if bits[name])
                  for var, names in enumerate(self.bits) if names}
        return lambda op: all(values[var] == value for var, value in self._effects[op.index])

    def one_state(self, states: Any) -> Any:
        """A single state of a nonempty set, as a BDD."""
        return self.bdd.cube(self.bdd.pick(states, care_vars=self.all_bits))


def _primed(name: str) -> str:
    return name + "'"


def _relation(cost: int, bdd: Any, written: frozenset[str], ops: frozenset[int]) -> Relation:
    return Relation(cost, bdd, written, bdd.dag_size, ops)
