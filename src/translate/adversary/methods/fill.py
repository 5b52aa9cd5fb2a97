"""`fill=`: complete a budget that a method left partly unused with another method.

The filling method attacks the task with the first method's removals already applied, with
the budget that remains; its choices are mapped back to the original operator indices.
"""

from __future__ import annotations

import copy
import dataclasses

from ...errors import SpecError
from ..core.spec import Key, choice
from ..core.method import AttackContext, AttackResult
from . import method_class

FILL_METHODS = ("none", "bruteforce", "random-plan")
FILL_KEY = Key("fill", choice(*FILL_METHODS), "none",
               "complete an unused budget with bruteforce or random-plan")


def complete(context: AttackContext, result: AttackResult) -> AttackResult:
    """Apply `fill=` to `result` when it removed fewer than k operators."""
    fill = context.spec.options.get("fill", "none")
    model = context.model
    plain = model.is_plain
    left = context.k - (len(result.removals) if plain else model.cost_of(result.units or []))
    if fill == "none" or left <= 0 or result.attacked_unsolvable:
        return result
    kept = [i for i in range(len(context.task.operators)) if i not in set(result.indices)]
    task = copy.copy(context.task)
    task.operators = [context.task.operators[i] for i in kept]
    spec = dataclasses.replace(context.spec, k=left, method=fill)
    sub_model, back = (None, []) if plain else model.remapped(kept, result.units or [], left)
    try:
        sub = method_class(fill)().attack(dataclasses.replace(context, task=task, spec=spec, model=sub_model))
    except SpecError as error:
        raise SpecError(f"fill={fill}: {error}") from None
    if not plain:
        result.units = (result.units or []) + [back[u] for u in sub.units or []]
    for removal in sub.removals:
        removal.index = kept[removal.index]
        removal.reason = f"fill ({fill}): {removal.reason}"
    result.removals += sub.removals
    result.attacked_unsolvable = sub.attacked_unsolvable
    result.timed_out = result.timed_out or sub.timed_out
    result.notes += [f"fill ({fill}): {note}" for note in sub.notes]
    result.extra["fill"] = {"method": fill, "removed": len(sub.removals), **sub.extra}
    return result
