"""`min-unsolvable`: the fewest operators (at most k) whose removal leaves no plan at all."""

from __future__ import annotations

from ..core.method import AttackContext, AttackResult, Method, Removal
from .exact import EXACT_KEYS, base_result, outcome_report, solve


class MinUnsolvableMethod(Method):
    name = "min-unsolvable"
    summary = "a smallest removal set (size <= k) that makes the task unsolvable"
    keys = EXACT_KEYS

    def attack(self, context: AttackContext) -> AttackResult:
        solver, outcome = solve(context, self.name, lambda s: s.fewest_to_unsolvable(context.k))
        result = base_result(outcome, solver)
        result.removals = [Removal(i, context.task.operators[i].name, makes_unsolvable=True,
                                   reason="smallest unsolvability set") for i in sorted(outcome.removed)]
        if outcome.proved and not outcome.unsolvable:
            result.notes.append(f"no set of at most {context.k} operators makes the task unsolvable")
        result.extra.update(outcome_report(outcome, solver))
        result.extra["min_removals"] = len(outcome.removed) if outcome.unsolvable else None
        return result
