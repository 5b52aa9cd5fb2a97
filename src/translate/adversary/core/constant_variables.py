"""Drop the SAS variables that no operator or axiom changes: they keep their initial value.

A Stackelberg task's follower (stackelberg.py) is the case: each follower action needs a leader fact
(`enabled_*`), a variable of its own that only leader actions change. Once the leader actions are
gone, those hundreds of variables are constants, which FD's translator would have compiled away had
they been static in the PDDL. Left in, they make every state wider and every heuristic slower:
on hiking ptesting-2-2-3 (compiled, 632 such variables) ipdb took 0.87 s for the optimum where the
plain task takes 0.15 s. An operator that needs another value of a constant can never apply and is
dropped; one that needs the initial value loses that precondition.
"""

from __future__ import annotations

from fast_downward.translate.sas_tasks import SASTask


def constant_variables(task: SASTask) -> set[int]:
    """Variables that no operator effect (conditional or not) or axiom writes and the goal does not name."""
    written = {var for op in task.operators for var, _, _, _ in op.pre_post}
    written |= {axiom.effect[0] for axiom in task.axioms}
    written |= {var for var, _ in task.goal.pairs}
    return set(range(len(task.variables.ranges))) - written


def drop_constant_variables(task: SASTask) -> list[int | None]:
    """Remove the constant variables from `task` in place; for each former operator index, its new
    index, or None where it needed a value a constant never has (the operator is gone)."""
    constant = constant_variables(task)
    init = task.init.values
    if not constant:
        return list(range(len(task.operators)))
    number = {}  # old variable -> new variable
    for var in range(len(task.variables.ranges)):
        if var not in constant:
            number[var] = len(number)

    def holds(conditions) -> bool:  # the constant part of a condition list holds initially
        return all(init[var] == value for var, value in conditions if var in constant)

    def kept(conditions) -> list[tuple[int, int]]:
        return [(number[var], value) for var, value in conditions if var not in constant]

    positions: list[int | None] = []
    operators = []
    for op in task.operators:
        if not holds(op.prevail):  # an effect's own precondition is on a written variable: never a constant
            positions.append(None)
            continue
        positions.append(len(operators))
        op.prevail = kept(op.prevail)
        op.pre_post = [(number[var], pre, post, kept(conditions)) for var, pre, post, conditions in op.pre_post
                       if holds(conditions)]  # an effect under a condition that never holds never fires
        operators.append(op)
    task.operators = operators
    axioms = []
    for axiom in task.axioms:
        if holds(axiom.condition):
            axiom.condition = kept(axiom.condition)
            axiom.effect = (number[axiom.effect[0]], axiom.effect[1])
            axioms.append(axiom)
    task.axioms = axioms
    for group in task.mutexes:
        group.facts = kept(group.facts)
    task.mutexes = [group for group in task.mutexes if len(group.facts) > 1]
    task.goal.pairs = kept(task.goal.pairs)
    task.init.values = [init[var] for var in number]
    variables = task.variables
    keep = list(number)  # the kept variables, in order
    variables.ranges = [variables.ranges[var] for var in keep]
    variables.axiom_layers = [variables.axiom_layers[var] for var in keep]
    variables.value_names = [variables.value_names[var] for var in keep]
    return positions
