"""SAS operators compiled once into flat fact lists: the one form every stage of the adversary reads.

FD's `SASOperator` keeps preconditions in two places (prevail and pre_post) and effects with
their conditions; the relaxed reasoning, the adversary's search and its heuristics all want
"preconditions as (var, value) facts" and "effects as facts", so they share this compilation.
"""

from __future__ import annotations

from dataclasses import dataclass

from fast_downward.translate.sas_tasks import SASTask

Fact = tuple[int, int]  # (variable, value)


@dataclass(frozen=True)
class CompiledOperator:
    """An operator as flat lists: preconditions, unconditional and conditional effects."""

    pre: tuple[Fact, ...]  # sorted by variable
    effects: tuple[Fact, ...]  # unconditional, in FD's order
    conditional: tuple[tuple[tuple[Fact, ...], int, int], ...]  # (conditions, var, value)
    cost: int

    @property
    def all_effects(self) -> tuple[Fact, ...]:
        """Every effect fact, conditions ignored (what the delete relaxation may make true)."""
        return self.effects + tuple((var, value) for _, var, value in self.conditional)


def compile_operator(op, unit_cost: bool) -> CompiledOperator:
    pre = dict(op.prevail)
    effects: list[Fact] = []
    conditional = []
    for var, before, after, conditions in op.pre_post:
        if before != -1:
            pre[var] = before
        if conditions:
            conditional.append((tuple(conditions), var, after))
        else:
            effects.append((var, after))
    return CompiledOperator(tuple(sorted(pre.items())), tuple(effects), tuple(conditional),
                            1 if unit_cost else op.cost)


def compile_operators(task: SASTask) -> list[CompiledOperator]:
    """Every operator of `task`, costs as FD counts them (all 1 without a metric)."""
    return [compile_operator(op, unit_cost=not task.metric) for op in task.operators]
