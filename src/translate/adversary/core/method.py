"""The one interface every attack method implements, and what it returns."""

from __future__ import annotations

import random
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar, Iterable, Sequence

from fast_downward.translate.sas_tasks import SASTask

from .budget import Budget
from .domain import DomainInfo
from .removal import RemovalModel, plain_model
from .spec import AdversarySpec, Key


@dataclass
class Removal:
    """One removed operator and what the adversary predicted its removal does."""

    index: int
    name: str
    predicted_cost: float | None = None
    predicted_damage: float | None = None
    makes_unsolvable: bool = False
    reason: str = ""

    def as_json(self) -> dict[str, Any]:
        return {"name": self.name, "predicted_cost": self.predicted_cost,
                "predicted_damage": self.predicted_damage,
                "makes_unsolvable": self.makes_unsolvable, "reason": self.reason}


def removals_of_units(context: "AttackContext", units: list[int], reason: str, **figures: Any) -> list[Removal]:
    """One Removal per operator of the chosen units (in unit order), the unit named in the reason."""
    return unit_removals(context.model, [op.name for op in context.task.operators], units, reason, set(), **figures)


def unit_removals(model: RemovalModel, names: Sequence[str], units: Iterable[int], reason: str,
                  seen: set[int], **figures: Any) -> list[Removal]:
    """removals_of_units for a model and operator names; operators in `seen` are left out (and added)."""
    removals = []
    for unit in units:
        label = "" if model.is_plain else f" (unit {model.units[unit].name}, cost {model.costs[unit]})"
        for op in sorted(model.units[unit].operators):
            if op not in seen:
                seen.add(op)
                removals.append(Removal(op, names[op], reason=reason + label, **figures))
    return removals


@dataclass
class AttackResult:
    removals: list[Removal] = field(default_factory=list)
    timed_out: bool = False
    attacked_unsolvable: bool | None = None
    base_cost: float | None = None
    notes: list[str] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)
    units: list[int] | None = None  # the removal units chosen (indices into the model), when unit-aware
    # plans of the task (operator indices, cost) the method's planner found; one that avoids the removals
    # is a plan of the attacked task, so keep=solvable's witness needs no search of its own
    plans: list[tuple[tuple[int, ...], float]] = field(default_factory=list)

    @property
    def indices(self) -> list[int]:
        return [removal.index for removal in self.removals]

    def remember(self, answer: Any) -> None:
        """Keep the plan of a planner answer (a PlanResult) that found one, as a possible witness."""
        if answer.solved:
            self.plans.append((tuple(answer.plan), answer.cost))


@dataclass
class AttackContext:
    """What a method gets: the task, the spec, the budget, a logger and an RNG."""

    task: SASTask
    spec: AdversarySpec
    budget: Budget
    log: Callable[[str], None] = print
    agent_search: list[str] = field(default_factory=list)
    domain: DomainInfo | None = None  # name, constants, schema hashes (for window tables)
    model: RemovalModel | None = None  # what may be removed (default: any k operators, cost 1 each)
    rng: random.Random = field(init=False)

    def __post_init__(self) -> None:
        self.rng = random.Random(self.spec.seed)
        if self.model is None:
            self.model = plain_model([op.name for op in self.task.operators], self.spec.k)

    @property
    def k(self) -> int:
        return self.spec.k


class Method(ABC):
    """An attack: choose up to k operators of `context.task` to remove."""

    name: ClassVar[str]
    keys: ClassVar[tuple[Key, ...]] = ()
    summary: ClassVar[str] = ""
    units: ClassVar[bool] = False  # honours surfaces, units with costs and keep=solvable (context.model)

    @abstractmethod
    def attack(self, context: AttackContext) -> AttackResult:
        ...
