"""select=damage's alternatives: a removal the agent shrugs off, taken together with what it falls back on.

One of several interchangeable operators is worth nothing to a greedy removal: without it the agent
takes another at the same cost. The exact optimum takes them all (data-network p02 k=4, an optimal
agent: both loads of data-0-1 onto server1 and two sends, 73 -> 115, where greedy removal reached 85;
hiking ptesting-1-2-3 k=4: the four drive_passenger actions from place1 to place0). A re-plan shows
the fallback: the units its plan meets that the plan it re-plans does not, of the removed unit's
action schema first, then the others (data-network p01 k=2, an optimal agent: without the send of
data-0-3 at one memory level the agent loads data-0-5 at another; removing both, 105 -> 137, the
optimum). A group starts at a candidate whose re-plan did not raise the cost, takes in its fallback
and re-plans again, until the cost rises, no fallback is left or the budget is spent: one re-plan per
member, the groups of a round advancing side by side (in parallel with jobs=). Under keep=solvable a
fallback whose removal leaves no plan is passed over once for the next (the other send of data-0-3
there). The group that adds the most cost per budget unit competes with the round's single removal
(window_damage).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from ..core.method import AttackContext, AttackResult
from ..core.surface import split_name
from ..oracle.fd_search import PlanResult
from ..oracle.session import PlanningSession
from ..relaxed.dead_ends import H2_PROOF


# Fallbacks a group may pass over because its re-plan without them had no plan (keep=solvable)
PASSES = 1


@dataclass
class Group:
    """Units removed together, the re-plan without all of them, the cost it adds per budget unit, and the
    fallbacks passed over since its last member (their removal left no plan)."""

    units: list[int]
    answer: PlanResult
    schemas: frozenset[str] = field(default_factory=frozenset)
    gain: float = -math.inf
    passed: frozenset[int] = frozenset()


def worth(answer: PlanResult) -> float | None:
    """What a re-plan shows the removal costs the agent at least: inf if unsolvable, the plan's cost, A*'s
    bound where it was cut off; None if it shows nothing."""
    if answer.unsolvable:
        return math.inf
    return answer.cost if answer.solved else answer.lower_bound


def gain_of(answer: PlanResult, base_cost: float, spent: int) -> float:
    """The cost a re-plan adds over `base_cost` per unit of budget `spent` (inf: unsolvable)."""
    value = worth(answer)
    return -math.inf if value is None else (value - base_cost) / max(spent, 1)


def replans(session: PlanningSession, result: AttackResult, removal_sets: list[frozenset[int]],
            figures: dict, counter: str | None = "alternatives_calls") -> list[PlanResult]:
    """Re-plans (in parallel), those that searched counted in `planner_calls` and `counter`, and kept as
    possible witnesses. A set h^2 proves dead needs no search (oracle/session.py)."""
    if not removal_sets:
        return []
    replies = session.plan_many(removal_sets, h2=True)
    searched = sum(reply.message != H2_PROOF for reply in replies)
    figures["planner_calls"] += searched
    if counter:
        figures[counter] += searched
    for reply in replies:
        result.remember(reply)
    return replies


def learn(known: list[tuple[float, frozenset[int]]], answer: PlanResult | None) -> None:
    """Keep a found plan as an upper bound for every removal set it avoids."""
    if answer is not None and answer.solved and answer.plan is not None:
        known.append((answer.cost, frozenset(answer.plan)))


def unit_schemas(context: AttackContext, unit: int) -> frozenset[str]:
    """The action schemas of a unit's operators."""
    return frozenset(split_name(context.task.operators[op].name)[0] for op in context.model.units[unit].operators)


def fallbacks(context: AttackContext, group: Group, base_plan: list[int], taken: set[int], left: int) -> list[int]:
    """The units the group's re-plan meets and `base_plan` does not, affordable with `left`, not in `taken`,
    the group or its passed-over ones: what the agent used instead; those of the group's schemas first,
    then those sharing the most arguments with the group's first member (data-network: the other load of
    the same data onto the same server, numbers aside), then in plan order."""
    model = context.model
    before = model.units_meeting(base_plan)
    first = [split_name(context.task.operators[op].name)[1] for op in model.units[group.units[0]].operators]
    found: dict[int, int] = {}
    for op in group.answer.plan or ():
        for unit in model.by_operator.get(op, ()):
            if unit in before or unit in taken or unit in group.units or unit in group.passed or unit in found \
                    or model.costs[unit] > left:
                continue
            args = split_name(context.task.operators[op].name)[1]
            found[unit] = (not unit_schemas(context, unit) & group.schemas,
                           -max(sum(a == b for a, b in zip(args, other)) for other in first))
    return sorted(found, key=found.__getitem__)  # stable: plan order among equals


def best_group(context: AttackContext, session: PlanningSession, result: AttackResult, removed: frozenset[int],
               base: PlanResult, starts: list[tuple[int, PlanResult | None]], taken: set[int], spent: int,
               figures: dict) -> Group | None:
    """The group of two or more units with the highest gain per budget unit among those grown from `starts`
    (candidates and their re-plans, None: not re-planned yet), or None where none raised the cost. A
    group grows while its re-plan costs no more than the plan, has a fallback and the budget allows;
    under keep=solvable, where its re-plan leaves no plan, it tries its next fallback instead (up to
    PASSES times in a row), else stops growing without its last member."""
    model = context.model
    missing = [unit for unit, answer in starts if answer is None]
    replies = iter(replans(session, result, [removed | model.units[unit].operators for unit in missing], figures))
    starts = [(unit, answer if answer is not None else next(replies)) for unit, answer in starts]
    growing = [Group([unit], answer, unit_schemas(context, unit)) for unit, answer in starts
               if answer.solved and answer.plan]
    done: list[Group] = []
    while growing and not context.budget.expired():
        steps = []
        for group in growing:
            left = model.budget - spent - model.cost_of(group.units)
            found = fallbacks(context, group, base.plan, taken, left)
            if found:
                steps.append((group, found[0]))
        if not steps:
            break
        sets = [removed | model.operators_of([*group.units, unit]) for group, unit in steps]
        replies = replans(session, result, sets, figures)
        growing = []
        for (group, unit), reply in zip(steps, replies):
            if reply.unsolvable and model.keep_solvable:
                if len(group.passed) < PASSES:
                    growing.append(replace(group, passed=group.passed | {unit}))
                continue
            grown = Group([*group.units, unit], reply, group.schemas)
            grown.gain = gain_of(reply, base.cost, model.cost_of(grown.units))
            if grown.gain > 0:  # the cost rose: a group (growing it further would cost a re-plan a member)
                done.append(grown)
            elif reply.solved and reply.plan:
                growing.append(grown)
    figures["alternatives_tried"] += len(starts)
    return max(done, key=lambda g: g.gain, default=None)
