"""Unsolvability proved by h^2 at the initial state, before an optimal search exhausts a state space.

Proving "no plan" with astar(lmcut()) means expanding every reachable state: a Stackelberg task
whose follower cannot reach the goal (nomystery-tc1 prob04, too little fuel) took 167 s that way,
while h^2 (relaxed/h2.py) shows the goal unreachable at once. The interdiction solver asks here for
searches that did not finish quickly.

Removing operators only removes plans and h^2 achievers, so a dead end stays one for every superset
of the removal set, and a set that is not an h^2 dead end makes every subset alive too: both are
remembered, so each set is computed at most once and most not at all.
"""

from __future__ import annotations

import threading
from typing import AbstractSet

from fast_downward.translate.sas_tasks import SASTask

from .h2 import H2Reachability, h2_native

MAX_FACTS, MAX_WORK, ASK_FIRST_WORK = 10_000, 500_000_000, 20_000_000
H2_PROOF = "h^2 dead end"  # the message of an unsolvable answer h^2 proved without a search


class DeadEnds:
    """Which removal sets leave the goal h^2-unreachable (C++; off without the library or when unsafe)."""

    def __init__(self, task: SASTask) -> None:
        self._task = task
        self._h2: H2Reachability | None = None  # built when first asked (0.24 s for 18518 operators)
        # One fixpoint sweep costs about operators x facts steps and the pair table facts^2 bytes:
        # small tasks ask before every search, large ones only for searches that ran long, huge never.
        facts = sum(task.variables.ranges)
        work = len(task.operators) * facts
        self.available = h2_native(task) and facts <= MAX_FACTS and work <= MAX_WORK
        self.ask_first = self.available and work <= ASK_FIRST_WORK
        self.dead: list[frozenset[int]] = []  # minimal known dead sets (supersets are dead too)
        self.alive: list[frozenset[int]] = []  # maximal known alive sets (subsets are alive too)
        self.computed = 0
        self._lock = threading.Lock()  # the interdiction solver asks from several threads

    def known_dead(self, removed: AbstractSet[int]) -> bool:
        return any(dead <= removed for dead in self.dead)

    def is_dead(self, removed: AbstractSet[int]) -> bool:
        """True when h^2 proves the task without `removed` unsolvable (False: not proved)."""
        with self._lock:
            return self._is_dead(frozenset(removed))

    def _is_dead(self, removed: frozenset[int]) -> bool:
        if self.known_dead(removed):
            return True
        if not self.available or any(removed <= alive for alive in self.alive):
            return False
        self.computed += 1
        if self._h2 is None:
            self._h2 = H2Reachability(self._task)
        if self._h2.dead_end(removed):
            self.dead = [d for d in self.dead if not removed <= d] + [removed]
            return True
        self.alive = [a for a in self.alive if not a <= removed] + [removed]
        return False
