"""Small hitting sets: sets of at most `limit` elements meeting every given set.

The implicit hitting-set loops of the exact attacks ask this again and again with a growing
collection; depth-first branching on the elements of an unhit set is exact and, for the small
budgets k of an attack, fast.
"""

from __future__ import annotations

from collections import Counter
from typing import Collection, Iterator, Sequence


def hitting_sets(sets: Sequence[Collection[int]], limit: int) -> Iterator[frozenset[int]]:
    """Hitting sets of size <= limit, each minimal along its branch; frequent elements first."""
    frequency = Counter(element for s in sets for element in set(s))
    ordered = [sorted(set(s), key=lambda e: (-frequency[e], e)) for s in sets]
    ordered.sort(key=len)
    seen: set[frozenset[int]] = set()

    def extend(chosen: frozenset[int], forbidden: frozenset[int]) -> Iterator[frozenset[int]]:
        unhit = next((s for s in ordered if chosen.isdisjoint(s)), None)
        if unhit is None:
            if chosen not in seen:
                seen.add(chosen)
                yield chosen
            return
        if len(chosen) == limit:
            return
        banned = set(forbidden)
        for element in unhit:
            if element in banned:
                continue
            yield from extend(chosen | {element}, frozenset(banned))
            banned.add(element)

    yield from extend(frozenset(), frozenset())


def find_hitting_set(sets: Sequence[Collection[int]], limit: int) -> frozenset[int] | None:
    """One hitting set of size <= limit, or None when none exists."""
    return next(hitting_sets(sets, limit), None)


def minimum_hitting_set(sets: Sequence[Collection[int]], limit: int) -> frozenset[int] | None:
    """A smallest hitting set of size <= limit (iterative deepening), or None."""
    for size in range(limit + 1):
        found = find_hitting_set(sets, size)
        if found is not None:
            return found
    return None
