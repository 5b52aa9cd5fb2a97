"""select=damage's last step: one removal swapped for another, where the set then costs the agent more.

Greedy removal keeps each round's dearest re-plan, and the optimum can be a set that no chain of dearest
re-plans reaches. Two optimal-agent examples: on tetris p03-4 k=4 greedy reaches 31 and the optimum is
33; on hiking ptesting-2-2-3 k=2 greedy reaches 12 and the optimum is 13 (two walks, each with the other
couple's tent). A dearer set must break the final plan, because a plan that avoids it still costs the
same. So a swap replaces one member with a unit of that plan, and the first swap that raises the cost is
kept; the passes repeat until none does, or until `verify=` re-plans have run out of their time
(on hiking ptesting-2-2-3, lmcut timed out on one, and the swap that reaches 13 came later). A swap
that leaves no plan is mostly proved so by h^2 without a search (data-network p02 k=2: blind search,
which won the planner race, had spent its 2 s cap on two such swaps, 4 s where the whole attack had
taken 0.7 s). This runs only against an optimal prediction. There a known plan that avoids the swapped
set bounds its cost, so most swaps need no planner call. A satisficing agent's costs do not rise
steadily as operators go, so the step is not used for it.
"""

from __future__ import annotations

from itertools import islice

from ..core.method import AttackContext, AttackResult
from ..oracle.fd_search import PlanResult
from ..oracle.session import PlanningSession
from ..relaxed.most_damaging import cheapest_avoiding
from .window_alternatives import learn, replans, worth


def swaps(context: AttackContext, session: PlanningSession) -> bool:
    """Whether the step runs: `swap=on` (the default) and an optimal prediction."""
    return context.spec.options.get("swap", "on") == "on" and session.oracle.planner.optimal


def improve(context: AttackContext, session: PlanningSession, result: AttackResult, chosen: list[int],
            final: PlanResult, known: list[tuple[float, frozenset[int]]], figures: dict,
            patience: int) -> list[tuple[int, PlanResult]]:
    """Swaps `chosen` in place while one raises the cost over `final`'s, until `patience` re-plans ran out
    of time; returns (position, re-plan) per swap."""
    model = context.model
    done: list[tuple[int, PlanResult]] = []
    jobs = max(1, session.oracle.jobs)
    while final.solved and final.plan and chosen and not context.budget.expired():
        trials = _trials(context, chosen, final, known, figures)  # lazy: each block's plans bound the next
        found = None
        while not context.budget.expired():
            block = list(islice(trials, jobs))
            if not block:
                break
            replies = replans(session, result, [removal for _, _, removal in block], figures, "swap_calls")
            for reply in replies:
                learn(known, reply)
            better = [(worth(reply), position, unit, reply) for (position, unit, _), reply in zip(block, replies)
                      if _dearer(reply, final, model.keep_solvable)]
            if better:
                found = max(better, key=lambda b: b[0])
                break
            figures["swaps_cut_off"] += sum(not (reply.solved or reply.unsolvable) for reply in replies)
            if figures["swaps_cut_off"] >= patience:  # re-plans out of time: the rest would cost as much
                return done
        if found is None:
            break
        _, position, unit, reply = found
        context.log(f"Adversary window (damage) swap: {model.units[chosen[position]].name} -> "
                    f"{model.units[unit].name}: {final.cost:g} -> "
                    f"{'unsolvable' if reply.unsolvable else f'{reply.cost:g}'}")
        chosen[position] = unit
        done.append((position, reply))
        figures["swaps"] += 1
        final = reply
    return done


def _trials(context: AttackContext, chosen: list[int], final: PlanResult,
            known: list[tuple[float, frozenset[int]]], figures: dict):
    """(position, unit, removal set) for each swap not bounded by a known plan, in plan order."""
    model = context.model
    on_plan = list(dict.fromkeys(unit for op in final.plan for unit in model.by_operator.get(op, ())))
    for position, member in enumerate(chosen):
        rest = chosen[:position] + chosen[position + 1:]
        left = model.budget - model.cost_of(rest)
        for unit in on_plan:
            if unit in chosen or model.costs[unit] > left:
                continue
            removal = model.operators_of([*rest, unit])
            if cheapest_avoiding(known, removal) <= final.cost:
                figures["swaps_bounded"] += 1
                continue
            yield position, unit, removal


def _dearer(reply: PlanResult, final: PlanResult, keep_solvable: bool) -> bool:
    """A swap worth keeping: a dearer plan (the next passes go on from it), or no plan where allowed."""
    if reply.unsolvable:
        return not keep_solvable
    return reply.solved and reply.plan is not None and reply.cost > final.cost
