"""How long a window attack may spend building a table for a new domain: what bruteforce would spend.

A first attack on a domain with no shipped or cached table used to build the whole table first (20
derived tasks, each brute-forced: 17x bruteforce's time on the target, median). With build-time=auto
the build gets the time bruteforce would take on this task, estimated from one timed planner call on
the target and the plan operators bruteforce would re-plan: those before the first whose removal cuts
the goal off in the delete relaxation (found in-process, as the scan does), in parallel batches of
`jobs`, for k rounds (one when that cut ends the attack). Spent time and one more call (fill='s own
plan of the target) are subtracted, and the build takes at most half the time left, so the attack
itself keeps the rest. The table, cut short, is cached; the next attack builds on it. Under keep=any,
when one affordable unit alone cuts the goal off in the delete relaxation (checked in-process on one
relaxed plan's units, as fill=damage does), nothing is built and no call is made: that unit is the
answer fill= gives, and bruteforce's scan stops at it (blocks, gripper, logistics, miconic at k=1).
"""

from __future__ import annotations

import math
import time

from ..core.method import AttackContext
from ..core.spec import positive_float
from ..oracle.session import PlanningSession
from ..relaxed.most_damaging import first_relaxed_cut
from ..relaxed.reachability import RelaxedTask, unsupported_features
from ..windows.estimate import RelaxedEstimate
from ..windows.task_view import TaskView
from .window_damage import relaxed_cut_unit

AUTO = "auto"


def build_time_value(text: str) -> str | float:
    """A SPEC `build-time=` value: auto, or seconds (0: build nothing now)."""
    if text == AUTO:
        return AUTO
    zero = text.strip()
    if zero and set(zero) <= set("0.") and zero.count(".") <= 1 and "0" in zero:  # 0, 0.0, 00
        return 0.0
    try:
        return positive_float(text)
    except ValueError:
        raise ValueError(f"expected auto or seconds >= 0 (0: build nothing now), got {text!r}") from None


def bruteforce_estimate(context: AttackContext) -> tuple[float, float]:
    """(seconds bruteforce would take on the target, seconds of its first planner call)."""
    session = PlanningSession.for_attack(context)
    try:
        start = time.monotonic()
        base = session.plan()
        call = time.monotonic() - start
        jobs = session.oracle.jobs
    finally:
        session.close()
    if not base.solved or not base.plan:
        return call, call
    relaxed = None if unsupported_features(context.task) else RelaxedTask(context.task)
    candidates = list(dict.fromkeys(base.plan))
    # under keep=solvable a cut does not end the scan: such candidates are passed over
    cut = None if context.model.keep_solvable else first_relaxed_cut(candidates, frozenset(), relaxed)
    planned = len(candidates) if cut is None else cut
    rounds = context.k if cut is None else 1
    return call * (1 + rounds * math.ceil(planned / max(1, jobs))), call


def build_seconds(context: AttackContext) -> tuple[float | None, str | None]:
    """The seconds this attack may build a table for (None: no limit), and a note saying why."""
    value = context.spec.options.get("build-time", AUTO)
    if value != AUTO:
        return float(value), None
    if not context.model.keep_solvable:
        view = TaskView(context.task)
        cut = relaxed_cut_unit(context, RelaxedEstimate(view), view)
        if cut is not None:
            return 0.0, (f"build-time=auto: no table building: removing {context.model.units[cut].name} alone cuts "
                         f"the goal off in the delete relaxation (fill= finds it in milliseconds, bruteforce "
                         f"by the plan operators before it)")
    estimate, call = bruteforce_estimate(context)
    seconds = max(0.0, estimate - context.budget.elapsed() - call)
    remaining = context.budget.remaining()
    capped = remaining is not None and seconds > remaining / 2
    if capped:  # the attack itself keeps half of what is left (barman p435-1: a 41 s call, 690 s estimated)
        seconds = remaining / 2
    return seconds, (f"build-time=auto: {seconds:.2f} s of table building (bruteforce on this task: about "
                     f"{estimate:.2f} s, from one {call:.2f} s planner call"
                     + ("; half the time left" if capped else "") + ")")
