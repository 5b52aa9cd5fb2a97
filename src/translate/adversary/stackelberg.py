"""Stackelberg-planning tasks (Speicher et al. AAAI 2018): leader actions `fix_*`, follower actions `attack_*`.

The leader is our adversary, the follower the agent. When every leader action is applicable at the
start and changes only facts that no follower action changes (and the goal does not mention), a set
of leader actions, in any order, only takes follower actions away: those whose preconditions the
changed facts now contradict. Each grounded leader action is then a removal unit over the follower's
task, with its cost from the task's metric, and every method works on these units. Leader actions
that need other leader actions first, change facts the follower changes, or would enable follower
actions need the leader's own search over its states, which this module does not do: they are
refused with FD's "unsupported" code, naming the action.
"""

from __future__ import annotations

import re
from pathlib import Path

from fast_downward.translate.sas_tasks import SASTask

from ..errors import SpecError, UnsupportedTask
from .core.constant_variables import drop_constant_variables
from .core.operators import compile_operators
from .core.removal import Unit
from .core.surface import split_name

LEADER_PREFIX, FOLLOWER_PREFIX = "fix_", "attack_"


def _schemas(task: SASTask) -> set[str]:
    return {split_name(op.name)[0] for op in task.operators}


def is_stackelberg(task: SASTask) -> bool:
    """Leader and follower actions by the planner's naming convention."""
    schemas = _schemas(task)
    return any(s.startswith(LEADER_PREFIX) for s in schemas) and any(s.startswith(FOLLOWER_PREFIX) for s in schemas)


def leaders_pruned(task: SASTask, domain: str | Path | None) -> bool:
    """A Stackelberg task whose leader actions the translator dropped (none applicable or relevant: seen on
    nomystery-tc1 prob08): only follower actions are left, and the domain declares leader actions."""
    schemas = _schemas(task)
    if domain is None or not schemas or not all(s.startswith(FOLLOWER_PREFIX) for s in schemas):
        return False
    try:
        text = Path(domain).read_text(errors="replace")
    except OSError:
        return False
    return re.search(rf"\(\s*:action\s+{LEADER_PREFIX}", text, re.IGNORECASE) is not None


def leader_indices(task: SASTask) -> list[int]:
    """The positions of the leader actions (fix_*) among the task's operators."""
    return [i for i, op in enumerate(task.operators) if split_name(op.name)[0].startswith(LEADER_PREFIX)]


def split_task(task: SASTask, leaders_optional: bool = False) -> list[Unit]:
    """Make `task` the follower's task (in place) and return the leader actions as units over it (none
    with `leaders_optional`, where the translator dropped them all)."""
    kinds = [split_name(op.name)[0] for op in task.operators]
    leaders = leader_indices(task)
    followers = [i for i, s in enumerate(kinds) if s.startswith(FOLLOWER_PREFIX)]
    others = [task.operators[i].name for i, s in enumerate(kinds)
              if not s.startswith((LEADER_PREFIX, FOLLOWER_PREFIX))]
    if others:
        raise SpecError(f"format=stackelberg: action {others[0]} is neither a leader (fix_*) nor a follower "
                        f"(attack_*) action")
    if not followers or not (leaders or leaders_optional):
        raise SpecError("format=stackelberg needs leader (fix_*) and follower (attack_*) actions")
    compiled = compile_operators(task)
    init = task.init.values
    follower_writes = {var for i in followers for var, _ in compiled[i].all_effects}
    goal_vars = {var for var, _ in task.goal.pairs}
    # follower positions by the facts and variables their preconditions name: a leader's changes are looked up,
    # not matched against every follower (632 leaders x 1264 followers took 1.4 s on hiking ptesting-2-2-3)
    needing: dict[tuple[int, int], set[int]] = {}
    needing_var: dict[int, set[int]] = {}
    for position, i in enumerate(followers):
        for var, value in compiled[i].pre:
            needing.setdefault((var, value), set()).add(position)
            needing_var.setdefault(var, set()).add(position)
    units = []
    for i in leaders:
        op, name = compiled[i], task.operators[i].name
        if any(init[var] != value for var, value in op.pre):
            raise UnsupportedTask(f"leader action {name} is not applicable at the start (it needs other leader "
                                  f"actions first): that needs a leader search, not supported")
        if op.conditional:
            raise UnsupportedTask(f"leader action {name} has conditional effects: not supported")
        changes = {var: value for var, value in op.effects if init[var] != value}
        for var in changes:
            if var in follower_writes or var in goal_vars:
                raise UnsupportedTask(f"leader action {name} changes a fact that follower actions change or the goal "
                                      f"names: that needs a leader search, not supported")
        enabled = set().union(*(needing.get(fact, ()) for fact in changes.items()))
        if enabled:
            raise UnsupportedTask(f"leader action {name} enables follower action "
                                  f"{task.operators[followers[min(enabled)]].name}: that needs a leader search, not supported")
        killed = frozenset().union(*(needing_var.get(var, set()) - needing.get((var, value), set())
                                     for var, value in changes.items()))
        units.append((name, killed, op.cost))
    task.operators = [task.operators[i] for i in followers]
    # the leader's facts are constants of the follower's task now: gone, as static facts are
    position = drop_constant_variables(task)
    return [Unit(name, frozenset(position[p] for p in killed if position[p] is not None), cost)
            for name, killed, cost in units]
