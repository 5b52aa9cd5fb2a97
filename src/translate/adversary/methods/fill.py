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

FILL_METHODS = ("auto", "none", "damage", "bruteforce", "random-plan")
FILL_KEY = Key("fill", choice(*FILL_METHODS), "auto",
               "complete an unused budget: damage (the window method's select=damage), bruteforce or "
               "random-plan; auto: damage after the window search (none with damage=none, Algorithm 2 as "
               "printed), else none")


def complete(context: AttackContext, result: AttackResult, auto: str = "none") -> AttackResult:
    """Apply `fill=` to `result` when it removed fewer than k operators; `auto` is the method's own choice."""
    fill = context.spec.options.get("fill", "auto")
    fill = auto if fill == "auto" else fill
    model = context.model
    plain = model.is_plain
    left = context.k - (len(result.removals) if plain else model.cost_of(result.units or []))
    if fill == "none" or left <= 0 or result.attacked_unsolvable:
        return result
    kept = [i for i in range(len(context.task.operators)) if i not in set(result.indices)]
    task = copy.copy(context.task)
    task.operators = [context.task.operators[i] for i in kept]
    method, options = fill, context.spec.options
    if fill == "damage":  # select=damage aims at the agent's plan where the window search found too few matches
        method, options = "window", {**options, "select": "damage", "cut": "none", "fill": "none"}
    spec = dataclasses.replace(context.spec, k=left, method=method, options=options)
    sub_model, back = (None, []) if plain else model.remapped(kept, result.units or [], left)
    try:
        sub = method_class(method)().attack(dataclasses.replace(context, task=task, spec=spec, model=sub_model))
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
    extra = {"damage": sub.extra["damage"]} if fill == "damage" else sub.extra
    result.extra["fill"] = {"method": fill, "removed": len(sub.removals), **extra}
    return result
