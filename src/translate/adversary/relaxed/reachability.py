"""Delete relaxation of a SAS task: reachability (h^max finite?), relaxed plans, certificates.

If the goal is unreachable when delete effects are ignored (h^max = infinity), the task is
unsolvable: this is the certificate the landmark attack reports and the tests re-check.
Conditional effects and axioms are refused (see `unsupported_features`), not approximated.
"""

from __future__ import annotations

from collections import deque
from typing import AbstractSet, Iterable

from fast_downward.translate.sas_tasks import SASTask

from ...errors import UnsupportedTask
from ..core.operators import Fact, compile_operators



def unsupported_features(task: SASTask) -> list[str]:
    """The task features that relaxed reasoning here cannot handle soundly."""
    features = []
    if task.axioms:
        features.append("axioms (derived predicates)")
    if any(cond for op in task.operators for _, _, _, cond in op.pre_post):
        features.append("conditional effects")
    return features


def goal_holds_initially(task: SASTask) -> bool:
    """Does the initial state satisfy the goal (axioms evaluated)? Then the empty plan is optimal,
    cost 0, and no removal can change that. FD's translator turns an empty goal into an axiom."""
    if not task.axioms:  # the common case: no task view to build
        return all(task.init.values[var] == value for var, value in task.goal.pairs)
    from ..windows.task_view import TaskView  # the axiom evaluator lives with the task view

    view = TaskView(task)
    return view.is_goal(view.init)


def require_supported(task: SASTask, who: str) -> None:
    """Refuse (FD's "unsupported" code) a task that relaxed reasoning cannot answer soundly. A task
    whose goal holds at the start needs no relaxed reasoning (an empty goal is an axiom in FD's
    translation), so it passes whatever its features."""
    features = unsupported_features(task)
    if features and not goal_holds_initially(task):
        raise UnsupportedTask(f"{who} does not support {' and '.join(features)}")


class RelaxedTask:
    """Operators as (preconditions, effects) fact lists, indexed by precondition."""

    def __init__(self, task: SASTask) -> None:
        self.init: list[Fact] = list(enumerate(task.init.values))
        self.goal: list[Fact] = list(task.goal.pairs)
        self.preconditions: list[list[Fact]] = []
        self.effects: list[list[Fact]] = []
        self.by_precondition: dict[Fact, list[int]] = {}
        for index, op in enumerate(compile_operators(task)):
            self.preconditions.append(list(op.pre))
            self.effects.append(list(op.all_effects))
            for fact in op.pre:
                self.by_precondition.setdefault(fact, []).append(index)
        self.no_precondition = [i for i, pre in enumerate(self.preconditions) if not pre]

    def reach(self, removed: AbstractSet[int] = frozenset()) -> dict[Fact, int | None]:
        """Reached facts -> the operator that first reached them (None for initial facts), in BFS order."""
        achiever: dict[Fact, int | None] = {fact: None for fact in self.init}
        missing = [len(pre) for pre in self.preconditions]
        queue: deque[int] = deque(i for i in self.no_precondition if i not in removed)
        for fact in self.init:
            self._release(fact, missing, removed, queue)
        while queue:
            op = queue.popleft()
            for fact in self.effects[op]:
                if fact not in achiever:
                    achiever[fact] = op
                    self._release(fact, missing, removed, queue)
        return achiever

    def _release(self, fact: Fact, missing: list[int], removed: AbstractSet[int], queue: deque) -> None:
        for op in self.by_precondition.get(fact, ()):
            missing[op] -= 1
            if missing[op] == 0 and op not in removed:
                queue.append(op)

    def goal_reachable(self, removed: AbstractSet[int] = frozenset()) -> bool:
        """False exactly when h^max of the initial state is infinite without `removed`."""
        reached = self.reach(removed)
        return all(fact in reached for fact in self.goal)

    def relaxed_plan(self, removed: AbstractSet[int] = frozenset()) -> frozenset[int] | None:
        """Operators of a relaxed plan (first achievers, back-chained from the goal); None if none."""
        achiever = self.reach(removed)
        if any(fact not in achiever for fact in self.goal):
            return None
        plan: set[int] = set()
        stack = [fact for fact in self.goal]
        seen: set[Fact] = set()
        while stack:
            fact = stack.pop()
            if fact in seen:
                continue
            seen.add(fact)
            op = achiever[fact]
            if op is not None and op not in plan:
                plan.add(op)
                stack.extend(self.preconditions[op])
        return frozenset(plan)


def certificate(task: SASTask, removed: Iterable[int]) -> dict:
    """The evidence that removing `removed` makes the task unsolvable, as the report shows it."""
    relaxed = RelaxedTask(task)
    removed = frozenset(removed)
    reached = relaxed.reach(removed)
    unreached = [fact for fact in relaxed.goal if fact not in reached]
    names = task.variables.value_names
    return {"landmark": sorted(task.operators[i].name for i in removed),
            "hmax_infinite": bool(unreached),
            "unreachable_goal_facts": [names[var][val] for var, val in unreached]}
