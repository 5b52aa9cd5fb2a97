"""`min-unsolvable`: the fewest operators (at most k) whose removal leaves no plan at all."""

from __future__ import annotations

from ...errors import SpecError
from ..core.method import AttackContext, AttackResult, Method, removals_of_units
from .exact import EXACT_KEYS, base_result, outcome_report, solve


class MinUnsolvableMethod(Method):
    name = "min-unsolvable"
    summary = "a smallest removal set (size <= k) that makes the task unsolvable"
    keys = EXACT_KEYS
    units = True

    def attack(self, context: AttackContext) -> AttackResult:
        if context.model.keep_solvable:
            raise SpecError("method min-unsolvable looks for removals that leave no plan: keep=solvable forbids them")
        solver, outcome = solve(context, self.name, lambda s: s.fewest_to_unsolvable(context.k))
        result = base_result(outcome, solver)
        result.units = sorted(outcome.removed)
        result.removals = removals_of_units(context, result.units, "smallest unsolvability set",
                                            makes_unsolvable=True)
        if outcome.proved and not outcome.unsolvable:
            result.notes.append(f"no set of at most {context.k} operators makes the task unsolvable")
        result.extra.update(outcome_report(outcome, solver))
        result.extra["min_removals"] = context.model.cost_of(outcome.removed) if outcome.unsolvable else None
        return result
