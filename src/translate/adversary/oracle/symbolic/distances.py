"""The whole task's goal distances as BDD layers, computed by one call of an attack and read by the others.

The oracle's questions all concern one task minus different removal sets. The first call that finds no
stored distances runs the backward side of its bidirectional search alone, to its end, for at most
BACKWARD_S of CPU; if it ends, its layers are stored and every question is an A* (astar.py); if not, the
search goes on from there as a bidirectional search (nothing lost where the question is the whole task's),
and so does every later call. The layers go into the oracle's temporary directory, one DDDMP file each,
the index last, under a lock.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import time
from pathlib import Path
from typing import Any

from .encoding import Encoding
from .search import CHECK_EVERY_S, Search, union

INDEX = "layers.json"
# CPU seconds the backward search gets: floortile p01-4-3-2's takes 1.6 s alone and more than 2 s beside
# FD's searches in a race (the two cores share caches); hiking ptesting-2-4-3's 1.3 s.
BACKWARD_S = 4.0
Layers = list[tuple[int, Any]]


def exhaust(search: Search, seconds: float) -> Layers | None:
    """Expand the backward side of `search` (the whole task's, no bound) alone until nothing is open, for at
    most `seconds` of CPU: its closed layers are then the exact goal distance of every state that can reach
    the goal. None if it does not end in time or within half the node limit; the search can then go on as
    a bidirectional search, its backward work not lost."""
    deadline = time.process_time() + seconds
    backward = search.sides[1]
    next_count = 0.0
    while backward.open:
        now = time.process_time()
        if now > deadline:
            return None
        if now >= next_count:  # counting live nodes collects garbage first: 0.6 of 1.6 s on floortile, each step
            next_count = now + CHECK_EVERY_S
            if len(search.enc.bdd) > search.node_limit // 2:
                return None
        search.expand(backward)
    return [(cost, union(layers)) for cost, layers in sorted(backward.closed_layers.items())]


class DistanceStore:
    """The distances of one task (and one assignment of its variables no operator writes) in `directory`."""

    def __init__(self, directory: Path, enc: Encoding) -> None:
        # The encoding decides variables no operator writes by the initial state: a call from another initial
        # state (the online loop's) with other such values has other distances, kept apart.
        static = ",".join(f"{var}={enc.static_value(var)}" for var in sorted(enc.static))
        self.directory = directory / hashlib.sha1(static.encode()).hexdigest()[:16]
        self.enc = enc

    def stored(self) -> Layers | None | bool:
        """The layers; None if an earlier call found they take too long; False if no call has tried."""
        with self._locked():
            return self._load()

    def save(self, layers: Layers | None) -> None:
        """Store the layers (None: the backward search did not end), unless another call has meanwhile."""
        with self._locked():
            if self._load() is False:
                self._store(layers)

    def _locked(self):
        self.directory.mkdir(parents=True, exist_ok=True)
        return _Lock(self.directory / "lock")

    def _load(self) -> Layers | None | bool:
        index = self.directory / INDEX
        if not index.is_file():
            return False
        data = json.loads(index.read_text())
        if not data["complete"]:
            return None
        return [(distance, self.enc.bdd.load(str(self.directory / f"layer-{number}.dddmp"))[0])
                for number, distance in enumerate(data["distances"])]

    def _store(self, layers: Layers | None) -> None:
        """The layers, then the index under a temporary name, renamed: a reader sees all layers or none."""
        for number, (_, layer) in enumerate(layers or []):
            self.enc.bdd.dump(str(self.directory / f"layer-{number}.dddmp"), [layer])
        temporary = self.directory / f".{INDEX}.{os.getpid()}"
        temporary.write_text(json.dumps({"complete": layers is not None,
                                         "distances": [distance for distance, _ in layers or []]}))
        temporary.replace(self.directory / INDEX)


class _Lock:
    """An exclusive flock on a file for a `with` block (released when the process ends, too)."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def __enter__(self) -> None:
        self.file = open(self.path, "w")
        fcntl.flock(self.file, fcntl.LOCK_EX)

    def __exit__(self, *exc) -> None:
        self.file.close()

