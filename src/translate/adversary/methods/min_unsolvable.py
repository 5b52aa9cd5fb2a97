"""`min-unsolvable`: the fewest operators (at most k) whose removal leaves no plan at all."""

from __future__ import annotations

from ..interdiction import InterdictionSolver
from .base import AttackContext, AttackResult, Method, Removal
from .exact import outcome_report
from .exact_support import EXACT_KEYS, optimal_oracle, require_supported


class MinUnsolvableMethod(Method):
    name = "min-unsolvable"
    summary = "a smallest removal set (size <= k) that makes the task unsolvable"
    keys = EXACT_KEYS

    def attack(self, context: AttackContext) -> AttackResult:
        require_supported(context.task, self.name)
        oracle = optimal_oracle(context)
        try:
            solver = InterdictionSolver(oracle)
            outcome = solver.fewest_to_unsolvable(context.k)
        finally:
            oracle.close()
        result = AttackResult(base_cost=solver.base.cost, timed_out=not outcome.proved,
                              attacked_unsolvable=outcome.unsolvable if outcome.proved else None)
        result.removals = [Removal(i, context.task.operators[i].name, makes_unsolvable=True,
                                   reason="smallest unsolvability set") for i in sorted(outcome.removed)]
        if outcome.proved and not outcome.unsolvable:
            result.notes.append(f"no set of at most {context.k} operators makes the task unsolvable")
        result.extra.update(outcome_report(outcome, solver))
        result.extra["min_removals"] = len(outcome.removed) if outcome.unsolvable else None
        return result
