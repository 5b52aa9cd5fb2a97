"""select=damage: the window method aimed at the agent's plan, for where no certificate answers.

Algorithm 2 removes what its own search happens to match. Under keep=solvable, a surface or units,
most of those matches end in operators the agent cannot do without (forbidden) or can do without
at no cost, and the attack removes nothing (floortile, openstacks). This selection aims where the
agent goes instead, and asks the planner only about a few candidates, where bruteforce asks about
every one:
1. predict the agent's plan (window_prediction): the agent's own search where it is known and
   satisficing, else the planner keys (by default the exact methods' race);
2. every affordable unit that breaks that plan is a candidate; h^FF without it (C++, milliseconds),
   from the initial state and from the state where the plan first needs it, estimates its damage;
   an infinite estimate is a relaxed dead end (passed over under keep=solvable, else it is a cut);
3. rank the candidates by estimated damage, then by the table count of the window the plan ends in
   at that unit's operator (the paper's table as prior), then by plan step;
4. re-plan without each of the best `verify=` candidates (in parallel), and the next `verify`, until
   a re-plan is dearer than the predicted plan (a candidate that a plan found avoids, as cheap as the
   predicted plan and the dearest re-plan so far, is skipped: it can neither raise the cost nor win;
   against a satisficing prediction the blocks go on while one beats the dearest re-plan before it,
   against an optimal one for one block more);
   remove the one whose re-plan is dearest, or with budget for two or more, a group of alternatives
   (window_alternatives) if it adds more per budget unit; repeat from 2 on that plan until the budget
   is spent.
   With verify=0, or when no re-plan answers in time, the best-ranked goes without one, and the next
   is ranked on the same plan; under keep=solvable, where no re-plan answers, only with a plan of the
   fallback (4 CPU s) without it, the next round's plan, and with none the rest of the budget is kept;
5. against an optimal prediction, swap one removal for a unit of the final plan while that raises the
   cost (window_swaps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..core.method import AttackContext, AttackResult, removals_of_units
from ..oracle.fd_search import UNSOLVABLE, PlanResult
from ..oracle.session import PlanningSession
from ..relaxed.most_damaging import cheapest_avoiding
from ..relaxed.reachability import RelaxedTask, unsupported_features
from ..windows.estimate import RelaxedEstimate
from ..windows.plan_windows import matches_along
from ..windows.table import WindowTable
from ..windows.task_search import trace
from ..windows.task_view import TaskView
from .window_alternatives import Group, best_group, gain_of, learn, replans, worth
from .window_prediction import AGENT, PRIMARY_CAP_S, prediction_session
from .window_swaps import improve, swaps

DEFAULT_VERIFY = 3
# CPU seconds for the fallback's plan where the primary only bounded the dearest re-plan's cost: such a
# removal can leave no plan at all, and lama-first took 22 s to prove floortile p03-4-3-2's second one
# unsolvable (the symbolic search had bounded it at 76 within its 2 s); one it cuts off is passed over
FALLBACK_CAP_S = 2 * PRIMARY_CAP_S


@dataclass
class Candidate:
    """A unit that breaks the predicted plan, and how promising it looks (_ranked sorts by these fields)."""

    damage: float  # h^FF increase from the initial state
    local: float  # h^FF increase from the state where the plan first uses the unit's operators
    count: int  # table count of the window ending there (0: no match)
    late: int  # minus the plan step, so earlier steps win ties
    unit: int


def damage_ranked(context: AttackContext, table: WindowTable, view: TaskView, result: AttackResult,
                  verify: int) -> None:
    """The selection above; fills `result` (units, removals, extra["damage"])."""
    model = context.model
    estimate = RelaxedEstimate(view)
    session = prediction_session(context)
    result.extra["threat"] = "agent-heuristic" if session.primary.name == AGENT else "blackbox"
    figures = {"rounds": 0, "candidates": 0, "relaxed_dead_ends": 0, "planner_calls": 1, "table_ranked": 0,
               "unverified": 0, "bounded": 0, "skipped_by_plan": 0, "no_rise": 0,
               "lowered": 0, "alternatives_tried": 0, "alternatives_calls": 0, "alternatives_taken": 0,
               "swaps": 0, "swap_calls": 0, "swaps_bounded": 0, "swaps_cut_off": 0}
    chosen: list[int] = []
    excluded: set[int] = set()  # units whose removal now leaves no plan (keep=solvable)
    outcomes: list[PlanResult | None] = []  # the re-plan after each removal (None: not re-planned)
    grouped: dict[int, int] = {}  # units removed with their alternatives: the group's size
    swapped: set[int] = set()  # units swapped in at the end (window_swaps)
    known: list[tuple[float, frozenset[int]]] = []  # (cost, operators) of every plan found: upper bounds
    spent = 0

    def next_pick(after: frozenset[int], answer: PlanResult, skip: set[int], spent_after: int) -> tuple | None:
        """The pick of the round greedy removal would play from `answer`'s plan without `after`."""
        following = _ranked(context, table, view, estimate, list(answer.plan), after, skip, spent_after, figures)
        if not following:
            return None
        return _verified(context, session, result, after, answer, following, verify, known, excluded, figures)[2]

    try:
        cut = None if model.keep_solvable else relaxed_cut_unit(context, estimate, view)
        if cut is not None:  # it breaks every plan, so it ranks first on any predicted one: no plan needed
            figures.update(candidates=1, relaxed_dead_ends=1, planner_calls=0, rounds=1)
            chosen.append(cut)
            outcomes.append(PlanResult(UNSOLVABLE))
            context.log(f"Adversary window (damage) removal 1: {model.units[cut].name} -> unsolvable")
        base = PlanResult(UNSOLVABLE) if cut is not None else session.plan()
        result.base_cost = base.cost
        result.remember(base)
        learn(known, base)
        while cut is None and not context.budget.expired():
            if base.unsolvable:
                result.attacked_unsolvable = True
                break
            if not base.solved or not base.plan:
                result.notes.append("window (select=damage): " + (
                    f"the adversary's planner found no plan ({base.status})" if not base.solved
                    else "the adversary's plan is empty; nothing to remove"))
                break
            removed = model.operators_of(chosen)
            round_start = context.budget.elapsed()
            ranked = _ranked(context, table, view, estimate, base.plan, removed, {*chosen, *excluded}, spent,
                             figures)
            if not ranked:
                break
            figures["rounds"] += 1
            if math.isinf(ranked[0].damage):  # a relaxed dead end, allowed: a certified cut
                pick, base = ranked[0], PlanResult(UNSOLVABLE)
                outcomes.append(base)
            elif verify == 0:  # the estimate alone; the next pick is ranked on the same predicted plan
                pick = ranked[0]
                outcomes.append(None)
            else:
                trial, answers, picked = _verified(context, session, result, removed, base, ranked, verify, known,
                                                   excluded, figures)
                allowed = [c for c in trial if c.unit not in excluded]
                if picked is None and trial and not allowed:  # keep=solvable forbids them all
                    continue
                if not trial:  # a known plan as cheap avoids every candidate: none raises the cost now
                    figures["no_rise"] += 1
                    pick = ranked[0]
                    outcomes.append(None)
                elif picked is None and model.keep_solvable:  # no allowed re-plan answered in time
                    follow = _fallback_plan(session, result, removed | model.units[allowed[0].unit].operators, figures)
                    if follow is None or not follow.solved:
                        result.notes.append(f"window (select=damage): no re-plan after {len(chosen)} removal(s) "
                                            "answered in time, nor the fallback for the best-ranked; the rest of "
                                            "the budget is kept")
                        break
                    figures["unverified"] += 1
                    pick, base = allowed[0], follow  # the estimate's pick: the fallback's plan is no re-plan
                    outcomes.append(None)
                    learn(known, follow)
                elif picked is None:  # the estimate decides, as with verify=0
                    figures["unverified"] += 1
                    pick = allowed[0]
                    outcomes.append(None)
                elif _cheaper(picked[1], base):  # by the prediction's own account the removal helps the agent
                    figures["lowered"] += 1
                    result.notes.append(f"window (select=damage): every re-plan after {len(chosen)} removal(s) was "
                                        f"cheaper than the predicted plan ({base.cost:g}); the rest of the budget is kept")
                    break
                else:
                    group = None if _no_time_for_groups(context, round_start, spent) else _group_instead(
                        context, session, result, removed, base, ranked, trial, answers, picked, verify,
                        {*chosen, *excluded}, spent, figures, next_pick)
                    if group is not None:  # its members go together, the last one's outcome the group's re-plan
                        chosen += group.units
                        spent += model.cost_of(group.units)
                        outcomes += [None] * (len(group.units) - 1) + [group.answer]
                        grouped.update(dict.fromkeys(group.units, len(group.units)))
                        learn(known, group.answer)
                        base = group.answer
                        names = " + ".join(model.units[u].name for u in group.units)
                        context.log(f"Adversary window (damage) removals {len(chosen) - len(group.units) + 1}-"
                                    f"{len(chosen)}: {names} (alternatives) -> {_after_text(group.answer, pick=None)}")
                        continue
                    settled = _settled(context, session, result, removed, base, trial, answers, picked, excluded,
                                       figures)
                    if settled is None:  # no plan to go on from among the answers in hand: look further
                        continue
                    pick, answer, follow = settled
                    figures["bounded"] += _bounded_only(answer)
                    learn(known, follow)
                    outcomes.append(answer)
                    base = follow
            chosen.append(pick.unit)
            spent += model.costs[pick.unit]
            figures["table_ranked"] += pick.count > 0
            after = _after_text(outcomes[-1], pick)
            context.log(f"Adversary window (damage) removal {len(chosen)}: {model.units[pick.unit].name} -> {after}")
        if swaps(context, session) and verify > 0 and outcomes and outcomes[-1] is base and base.solved:
            # base is the re-plan without every removal (not an estimate's pick, nor a fallback's plan)
            for position, answer in improve(context, session, result, chosen, base, known, figures, verify):
                outcomes[position] = base = answer
                swapped.add(chosen[position])
        if base.unsolvable and chosen:
            result.attacked_unsolvable = True
    finally:
        figures["planner"] = session.report()
        session.close()
    result.timed_out = context.budget.expired()
    if not model.is_plain:
        result.units = list(chosen)
    for unit, outcome in zip(chosen, outcomes):
        reason = ("swapped in at the end: " + _reason(outcome) if unit in swapped else
                  f"one of {grouped[unit]} alternatives, removed together (a re-plan without all of them)"
                  if unit in grouped else _reason(outcome))
        result.removals += removals_of_units(
            context, [unit], f"window (select=damage): {reason}", predicted_cost=outcome and outcome.cost,
            makes_unsolvable=bool(outcome and outcome.unsolvable))
    result.extra["damage"] = figures


def relaxed_cut_unit(context: AttackContext, estimate: RelaxedEstimate, view: TaskView) -> int | None:
    """An affordable unit whose removal alone cuts the goal off in the delete relaxation, or None.

    Such a unit meets every relaxed plan, so one relaxed plan's units are the only ones to try (openstacks
    p20_3 under cut=none: the fill's first plan took 3 s; these checks take milliseconds)."""
    if unsupported_features(context.task):
        return None
    plan = RelaxedTask(context.task).relaxed_plan()
    if plan is None:
        return None
    model = context.model
    for unit in model.affordable(sorted(model.units_meeting(plan))):
        if math.isinf(estimate.h_ff(view.init, model.units[unit].operators)):
            return unit
    return None


def _ranked(context: AttackContext, table: WindowTable, view: TaskView, estimate: RelaxedEstimate,
            plan: list[int], removed: frozenset[int], skip: set[int], spent: int,
            figures: dict) -> list[Candidate]:
    """The affordable units breaking `plan` (with `removed` gone), not in `skip` (chosen or excluded), most
    promising first (relaxed dead ends dropped under keep=solvable)."""
    model = context.model
    states = trace(view, plan)
    counts = {op: entry.count for _, op, entry in matches_along(view, table, plan)}
    first_step: dict[int, int] = {}
    for step, op in enumerate(plan):
        first_step.setdefault(op, step)
    before = estimate.h_ff(view.init, removed)
    candidates = []
    for unit in model.affordable(sorted(model.units_meeting(plan)), spent):
        if unit in skip:
            continue
        ops = model.units[unit].operators
        without = removed | ops
        after = estimate.h_ff(view.init, without)
        figures["candidates"] += 1
        if math.isinf(after):
            figures["relaxed_dead_ends"] += 1
            if model.keep_solvable:
                continue
        step = min(first_step[op] for op in ops if op in first_step)
        state = states[step]
        local = estimate.h_ff(state, without) - estimate.h_ff(state, removed)
        count = max((counts.get(op, 0) for op in ops), default=0)
        candidates.append(Candidate(after - before, local, count, -step, unit))
    candidates.sort(key=lambda c: (c.damage, c.local, c.count, c.late, -c.unit), reverse=True)
    return candidates


def _verified(context: AttackContext, session: PlanningSession, result: AttackResult, removed: frozenset[int],
              base: PlanResult, ranked: list[Candidate], verify: int, known: list[tuple[float, frozenset[int]]],
              excluded: set[int], figures: dict) -> tuple[list[Candidate], list[PlanResult], tuple | None]:
    """The candidates re-planned this round, their answers and the dearest (_dearest): blocks of
    `verify` re-plans in ranked order until a re-plan is dearer than `base` (or unsolvable where
    allowed), or none are left.

    Where the first block raises nothing, removing its dearest would spend budget for nothing
    (data-network p03 k=1: the three best by h^FF all re-planned at 78, the base cost; bruteforce
    found 100). A candidate that a known plan avoids cannot cost more than that plan, so one whose
    known bound is no dearer than `base` and than the dearest re-plan so far is skipped without a call
    (it could not raise the cost, nor win); every re-plan adds a plan. Only where the prediction is
    optimal: a satisficing agent need not find the known plan (floortile p03-4-3-2 k=1, the paper's agent:
    with such skips, every re-plan made was cheaper than its plan and nothing was removed; without,
    82 -> 84). The calls go out `jobs` at a
    time, so a plan found by one re-plan already skips candidates of the same block (with one job,
    hiking ptesting-1-2-3 k=1 re-planned 8 of its 11 candidates in blocks of 3 sent at once).

    A satisficing prediction's re-plan costs follow the ranking loosely (barman, the paper's agent: 61-91,
    unrelated to h^FF), so there the blocks go on while one finds a removal dearer than every block before
    it (barman p435-3 k=1: the first block's dearest gave 71, the second block's 81; bruteforce 79). An
    optimal prediction's follow it more closely, and it plays one block after the first that raises the
    cost (data-network p01 k=1, the optimal agent: 107 in the first block, 109, the optimum, in the next)."""
    model = context.model
    trial: list[Candidate] = []
    answers: list[PlanResult] = []
    picked = None
    pool = list(ranked)
    in_block = 0  # re-plans since the last look at whether one raised the cost
    jobs = max(1, session.oracle.jobs)
    sound = session.oracle.planner.optimal  # a known plan bounds an optimal re-plan, not a satisficing one
    bar = -math.inf  # the dearest re-plan's worth before this block
    one_more = False  # an optimal prediction's block after the first that raised the cost: played
    while pool and not context.budget.expired():
        batch: list[Candidate] = []
        while pool and len(batch) < min(jobs, verify - in_block):
            candidate = pool.pop(0)
            if sound and base.cost is not None and cheapest_avoiding(known, removed | model.units[candidate.unit].operators) \
                    <= max(base.cost, _value(picked)):
                figures["skipped_by_plan"] += 1
                continue
            batch.append(candidate)
        if not batch:
            break
        replies = replans(session, result, [removed | model.units[c.unit].operators for c in batch], figures, None)
        for candidate, reply in zip(batch, replies):
            learn(known, reply)
            if reply.unsolvable and model.keep_solvable:
                excluded.add(candidate.unit)  # and every superset of the removals: forbidden for good
        trial += batch
        answers += replies
        picked = _dearest(trial, answers, model.keep_solvable)
        in_block += len(batch)
        if in_block >= verify:
            raised = picked is not None and _raises(picked[1], base.cost)
            if raised and ((sound and one_more) or (not sound and _value(picked) <= bar)):
                break
            one_more = one_more or (raised and sound)
            bar = _value(picked)
            in_block = 0
    return trial, answers, picked


def _no_time_for_groups(context: AttackContext, round_start: float, spent: int) -> bool:
    """Whether the time left is short of a round's worth for the groups and one for each removal the budget
    still allows after this round's (at this round's pace so far): there the next rounds come first
    (floortile p03-4-3-2 k=2, the paper's agent, 60 s: its first round took 22 s, the groups used up the
    rest, and the second removal was never made: 84 where greedy removal reached 86)."""
    remaining = context.budget.remaining()
    if remaining is None:
        return False
    model = context.model
    later = (model.budget - spent) // max(1, min(model.costs, default=1)) - 1  # removals after this round's
    pace = context.budget.elapsed() - round_start
    return remaining < pace * (1 + max(0, later))


def _group_instead(context: AttackContext, session: PlanningSession, result: AttackResult, removed: frozenset[int],
                   base: PlanResult, ranked: list[Candidate], trial: list[Candidate], answers: list[PlanResult],
                   picked: tuple, verify: int, taken: set[int], spent: int, figures: dict, next_pick) -> Group | None:
    """A group of alternatives (window_alternatives) grown from the first `verify` ranked candidates (from all,
    where the dearest single re-plan does not raise the cost: hiking ptesting-1-2-3 k=4, the optimal agent,
    the four interchangeable drive_tent actions ranked fifth and later), when it adds more cost per budget
    unit than the dearest single re-plan; else None.

    A pair that would spend the rest of the budget is weighed against the round greedy removal would play
    after the single pick instead (tetris p02-4 k=2, optimal: the pair re-planned at 19, the single
    at 12 and the single and the next round's pick at 22, the optimum): `next_pick(removed, plan result,
    skip, spent)` plays that round's re-plans, which hit the session's cache when the round is played."""
    model = context.model
    if context.spec.options.get("alternatives", "on") == "off" or model.budget - spent < 2 or not base.plan:
        return None
    replans = {c.unit: a for c, a in zip(trial, answers)}
    single, answer = picked
    starts = [(c.unit, replans.get(c.unit)) for c in ranked if c.unit not in taken]
    if _raises(answer, base.cost):  # else no single removal helps, and every candidate may start a group
        starts = starts[:verify]
    group = best_group(context, session, result, removed, base, starts, taken, spent, figures) if starts else None
    if group is None or group.gain <= gain_of(answer, base.cost, model.costs[single.unit]):
        return None
    if not (group.answer.solved or (group.answer.unsolvable and not model.keep_solvable)):
        return None
    left = model.budget - spent - model.costs[single.unit]
    if len(group.units) == 2 and model.cost_of(group.units) == model.budget - spent and left > 0 \
            and answer.solved and answer.plan:
        greedy = next_pick(removed | model.units[single.unit].operators, answer, {*taken, single.unit},
                           spent + model.costs[single.unit])
        if greedy and _value(greedy) >= worth(group.answer):
            return None
    figures["alternatives_taken"] += 1
    return group


def _settled(context: AttackContext, session: PlanningSession, result: AttackResult, removed: frozenset[int],
             base: PlanResult, trial: list[Candidate], answers: list[PlanResult], picked: tuple,
             excluded: set[int], figures: dict) -> tuple[Candidate, PlanResult, PlanResult] | None:
    """The pick, its re-plan and the plan to go on from: the dearest re-plan's own plan or, where the
    primary only bounded it, the fallback's. Where the fallback finds none, or proves that the removal
    leaves none (keep=solvable), the unit is excluded and the next dearest answer in hand that still
    raises the cost is taken, without re-planning the round (floortile p03-4-3-2 k=2, optimal
    prediction: a re-plan bounded at 102 was unsolvable, and the round re-planned from scratch until
    the budget ran out, where a finished re-plan at 64 was in hand). None when no such answer is left."""
    model = context.model
    while picked is not None:
        pick, answer = picked
        follow = answer
        if _bounded_only(answer):  # a plan to go on from
            follow = _fallback_plan(session, result, removed | model.units[pick.unit].operators, figures)
        if follow is not None and not (follow.unsolvable and model.keep_solvable):
            return pick, answer, follow
        excluded.add(pick.unit)  # no plan to go on from, or none at all
        left = [(c, a) for c, a in zip(trial, answers) if c.unit not in excluded]
        picked = _dearest([c for c, _ in left], [a for _, a in left], model.keep_solvable)
        if picked is not None and not _raises(picked[1], base.cost):
            return None
    return None


def _value(picked: tuple | None) -> float:
    """What the dearest re-plan so far is worth (-inf: none yet): the bar a skipped candidate cannot pass."""
    value = None if picked is None else worth(picked[1])
    return -math.inf if value is None else value


def _raises(answer: PlanResult, cost: float | None) -> bool:
    """Whether a re-plan shows the removal dearer than `cost`: unsolvable, a dearer plan, or a higher bound."""
    if cost is None:
        return True
    value = worth(answer)
    return value is not None and value > cost


def _dearest(trial: list[Candidate], answers: list[PlanResult],
             keep_solvable: bool) -> tuple[Candidate, PlanResult] | None:
    """The candidate whose re-plan costs most (unsolvable: most of all, unless forbidden); the
    better-ranked on ties; None when no re-plan gave an answer that counts.

    An optimal search cut off by its cap still proves its last f-layer a lower bound: the candidate
    wins when that bound is at least every re-plan that finished (its optimum is no lower, and A* had
    not yet found a plan at that cost). These are often the dearest candidates, since A* takes longer
    the costlier the task becomes (tetris p03-4: bound 13, tied with the dearest finished re-plan;
    optimum 16)."""
    best = None
    for candidate, answer in zip(trial, answers):
        if answer.unsolvable and keep_solvable:
            continue
        value = worth(answer)
        if value is None:
            continue
        if best is None or value > best[0] or (value == best[0] and best[2].solved and not answer.solved):
            best = (value, candidate, answer)
    return None if best is None else (best[1], best[2])


def _fallback_plan(session: PlanningSession, result: AttackResult, removed: frozenset[int],
                   figures: dict) -> PlanResult | None:
    """The fallback's answer without `removed` (a plan, or a proof that none is left), within FALLBACK_CAP_S:
    the next round's prediction where the primary only bounded the re-plan or none answered, and under
    keep=solvable the check that a plan is left (nomystery-tc8 prob29 k=2, the paper's agent: a pick no
    re-plan answered for left no plan, the witness search spent the rest of the 60 s on it, and it was
    undone). None when the fallback finds no plan and proves nothing."""
    figures["planner_calls"] += 1
    follow = session.plan_fallback(removed, cpu_limit=FALLBACK_CAP_S)
    if follow is None or not (follow.solved or follow.unsolvable):
        return None
    result.remember(follow)
    return follow


def _cheaper(answer: PlanResult, base: PlanResult) -> bool:
    """A finished re-plan cheaper than the plan it re-plans: only a satisficing prediction does that
    (the paper's agent on floortile p03-4-3-2, keep=solvable: 82 -> 88 after one removal, then every second
    removal it tried re-planned at 78 or less, and k=2 ended at 78 where bruteforce reached 82)."""
    return answer.solved and base.solved and answer.cost < base.cost


def _bounded_only(answer: PlanResult) -> bool:
    """A re-plan that neither finished nor proved the task unsolvable, known only by its lower bound."""
    return not (answer.solved or answer.unsolvable)


def _reason(outcome: PlanResult | None) -> str:
    """Why a unit was removed, for the report."""
    if outcome is None:
        return "best-ranked by relaxed damage"
    if _bounded_only(outcome):
        return f"dearest re-plan of the best-ranked: optimum at least {outcome.lower_bound:g} (A*'s f-layer at its cap)"
    return "dearest re-plan of the best-ranked"


def _after_text(outcome: PlanResult | None, pick: Candidate | None) -> str:
    """What a removal did, for the log line."""
    if outcome is None:
        return f"h^FF +{pick.damage:g}"
    if outcome.unsolvable:
        return "unsolvable"
    return f"{outcome.cost:g}" if outcome.solved else f">= {outcome.lower_bound:g} (A* bound)"
