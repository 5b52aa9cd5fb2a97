"""Small hitting sets: sets of at most `limit` elements meeting every given set.

The implicit hitting-set loops of the exact attacks ask this again and again with a growing
collection; depth-first branching on the elements of an unhit set is exact and, for the small
budgets k of an attack, fast.
"""

from __future__ import annotations

from collections import Counter
from typing import Collection, Iterator, Sequence


def hitting_sets(sets: Sequence[Collection[int]], limit: int, costs: Sequence[int] | None = None,
                 nogoods: Sequence[frozenset[int]] = ()) -> Iterator[frozenset[int]]:
    """Hitting sets of cost <= limit (size, without `costs`), each minimal along its branch; frequent
    elements first. A set containing one of the `nogoods` is never returned (nor extended)."""
    frequency = Counter(element for s in sets for element in set(s))
    ordered = [sorted(set(s), key=lambda e: (-frequency[e], e)) for s in sets]
    ordered.sort(key=len)
    seen: set[frozenset[int]] = set()

    def cost(element: int) -> int:
        return 1 if costs is None else costs[element]

    def extend(chosen: frozenset[int], spent: int, forbidden: frozenset[int]) -> Iterator[frozenset[int]]:
        unhit = next((s for s in ordered if chosen.isdisjoint(s)), None)
        if unhit is None:
            if chosen not in seen:
                seen.add(chosen)
                yield chosen
            return
        banned = set(forbidden)
        for element in unhit:
            if element in banned:
                continue
            grown = chosen | {element}
            # too dear, or a no-good: so it stays in every sibling's subtree (they only spend more)
            if spent + cost(element) > limit or (nogoods and any(nogood <= grown for nogood in nogoods)):
                banned.add(element)
                continue
            yield from extend(grown, spent + cost(element), frozenset(banned))
            banned.add(element)

    yield from extend(frozenset(), 0, frozenset())


def find_hitting_set(sets: Sequence[Collection[int]], limit: int, costs: Sequence[int] | None = None,
                     nogoods: Sequence[frozenset[int]] = ()) -> frozenset[int] | None:
    """One hitting set of cost (size) <= limit, or None when none exists."""
    return next(hitting_sets(sets, limit, costs, nogoods), None)


def minimum_hitting_set(sets: Sequence[Collection[int]], limit: int) -> frozenset[int] | None:
    """A smallest hitting set of size <= limit (iterative deepening), or None."""
    for size in range(limit + 1):
        found = find_hitting_set(sets, size)
        if found is not None:
            return found
    return None
