"""D* Lite, optimized version (Koenig & Likhachev 2002, Fig. 4) with key modifier k_m.

The agent searches backwards from the goal, moves one cell per step and, when cells change,
repairs its g/rhs values incrementally instead of re-planning from scratch. The priority queue
is a binary heap with lazy deletion; equal keys are ordered by cell id, and equally short moves
by (agent heuristic to the goal, N/E/S/W order), so every run is deterministic.
"""
from __future__ import annotations

import heapq
from typing import Iterable

from .grid import Grid, MazeError
from .heuristics import cell_heuristic

INF = float("inf")


class DStarLite:
    """A D* Lite agent on a private copy of the maze; ``block`` tells it about a new wall."""

    def __init__(self, grid: Grid, heuristic: str = "euclidean") -> None:
        grid.validate(require_path=False)
        self.width, self.goal, self.start = grid.width, grid.goal, grid.start
        self.heuristic = heuristic
        self.h = cell_heuristic(heuristic, grid.width)
        # h(start, s) memoized per agent cell; shared by clones (it depends on geometry only).
        self.h_from: dict[int, dict[int, float]] = {}
        self.nbrs = grid.neighbours()
        self.walls = bytearray(grid.walls)
        n = len(self.walls)
        self.g = [INF] * n
        self.rhs = [INF] * n
        self.km = 0.0
        self.last = self.start
        self.heap: list[tuple[float, float, int]] = []
        self.queued: dict[int, tuple[float, float]] = {}
        self.expansions = 0
        self.travelled = [self.start]
        self.rhs[self.goal] = 0
        self._push(self.goal, (self.h(self.start, self.goal), 0))
        self.compute_shortest_path()

    # --- priority queue -------------------------------------------------------------
    def _push(self, s: int, key: tuple[float, float]) -> None:
        self.queued[s] = key
        heapq.heappush(self.heap, (key[0], key[1], s))

    def _h_start(self, s: int) -> float:
        row = self.h_from.setdefault(self.start, {})
        value = row.get(s)
        if value is None:
            value = row[s] = self.h(self.start, s)
        return value

    def _key(self, s: int) -> tuple[float, float]:
        m = min(self.g[s], self.rhs[s])
        return (m + self._h_start(s) + self.km, m)

    def _update_vertex(self, u: int) -> None:
        if self.g[u] != self.rhs[u]:
            key = self._key(u)
            if self.queued.get(u) != key:
                self._push(u, key)
        elif u in self.queued:
            del self.queued[u]  # the heap entry becomes stale and is skipped later

    def _best_successor_cost(self, u: int) -> float:
        if self.walls[u]:
            return INF
        best = INF
        g, walls = self.g, self.walls
        for s in self.nbrs[u]:
            if not walls[s] and g[s] + 1 < best:
                best = g[s] + 1
        return best

    # --- planning ---------------------------------------------------------------------
    def compute_shortest_path(self) -> None:
        # Hot loop: keys and UpdateVertex are inlined, everything is a local (pure-Python speed).
        g, rhs, heap, queued, walls, nbrs = self.g, self.rhs, self.heap, self.queued, self.walls, self.nbrs
        goal, start, km, h = self.goal, self.start, self.km, self.h
        push, pop = heapq.heappush, heapq.heappop
        h_row = self.h_from.setdefault(start, {})
        expansions = 0
        while heap:
            k1, k2, u = heap[0]
            if queued.get(u) != (k1, k2):
                pop(heap)
                continue
            ms = g[start] if g[start] < rhs[start] else rhs[start]
            if not ((k1, k2) < (ms + km, ms) or rhs[start] > g[start]):
                break
            pop(heap)
            del queued[u]
            gu, ru = g[u], rhs[u]
            m = gu if gu < ru else ru
            hu = h_row.get(u)
            if hu is None:
                hu = h_row[u] = h(start, u)
            k_new = (m + hu + km, m)
            if (k1, k2) < k_new:
                queued[u] = k_new
                push(heap, (k_new[0], k_new[1], u))
            elif gu > ru:
                expansions += 1
                g[u] = ru
                if not walls[u]:
                    cand = ru + 1
                    for s in nbrs[u]:
                        if s != goal and not walls[s] and cand < rhs[s]:
                            rhs[s] = cand
                            if g[s] != cand:  # UpdateVertex(s), inlined
                                hs = h_row.get(s)
                                if hs is None:
                                    hs = h_row[s] = h(start, s)
                                m = g[s] if g[s] < cand else cand
                                key = (m + hs + km, m)
                                if queued.get(s) != key:
                                    queued[s] = key
                                    push(heap, (key[0], key[1], s))
                            elif s in queued:
                                del queued[s]
            else:
                expansions += 1
                g[u] = INF
                for s in nbrs[u] + (u,):
                    if s != goal and (s == u or walls[s] or walls[u] or rhs[s] == gu + 1):
                        rhs[s] = self._best_successor_cost(s)
                    self._update_vertex(s)
        self.expansions += expansions

    def update_cells(self, changes: Iterable[tuple[int, bool]]) -> None:
        """Tell the agent that cells became blocked (True) or free (False), then repair."""
        changes = [(c, b) for c, b in changes if bool(self.walls[c]) != b]
        if not changes:
            return
        for c, blocked in changes:
            if blocked and c in (self.start, self.goal):
                raise MazeError("cannot put a wall on the agent's cell or on the goal")
        self.km += self.h(self.last, self.start)
        self.last = self.start
        walls, g, rhs, goal = self.walls, self.g, self.rhs, self.goal
        for x, blocked in changes:
            old_x = walls[x]
            walls[x] = 1 if blocked else 0
            for u in self.nbrs[x]:
                for a, b in ((x, u), (u, x)):
                    c_old = INF if (old_x or walls[u]) else 1
                    c_new = INF if (walls[a] or walls[b]) else 1
                    if c_old == c_new:
                        continue
                    if a != goal:
                        if c_old > c_new:
                            rhs[a] = min(rhs[a], c_new + g[b])
                        elif rhs[a] == c_old + g[b]:
                            rhs[a] = self._best_successor_cost(a)
                    self._update_vertex(a)
            if blocked and x != goal:
                rhs[x] = INF
                self._update_vertex(x)
        self.compute_shortest_path()

    def block(self, cell: int) -> None:
        self.update_cells(((cell, True),))

    # --- acting -------------------------------------------------------------------------
    def cost_to_go(self) -> float:
        """Length of the agent's current plan (INF when the goal is unreachable)."""
        return self.rhs[self.start]

    def next_cell(self, at: int | None = None) -> int | None:
        """The move the agent would make from ``at`` (default: its cell), or None if stuck."""
        s = self.start if at is None else at
        best, best_tie, choice = INF, INF, None
        g, walls, h, goal = self.g, self.walls, self.h, self.goal
        for n in self.nbrs[s]:
            if walls[n]:
                continue
            c = g[n] + 1
            if c < best or (c == best and h(n, goal) < best_tie):
                best, best_tie, choice = c, h(n, goal), n
        return None if best == INF else choice

    def planned_path(self) -> list[int] | None:
        """The cells the agent will visit if nothing changes (its cell and goal included)."""
        if self.cost_to_go() == INF:
            return None
        path = [self.start]
        while path[-1] != self.goal:
            nxt = self.next_cell(path[-1])
            if nxt is None or len(path) > len(self.walls):
                return None
            path.append(nxt)
        return path

    def step(self) -> int | None:
        """Move one cell along the plan; returns the new cell or None if the goal is unreachable."""
        nxt = self.next_cell()
        if nxt is None:
            return None
        self.start = nxt
        self.travelled.append(nxt)
        return nxt

    def move_to(self, cell: int, travelled: list[int]) -> None:
        """Put the agent on ``cell`` with the given history (an adversary re-syncing its model
        of the agent with where the real one went): k_m grows as for a move, then repair."""
        self.km += self.h(self.last, cell)
        self.last = self.start = cell
        self.travelled = list(travelled)
        self.compute_shortest_path()

    def travelled_cost(self) -> int:
        return len(self.travelled) - 1

    def clone(self) -> "DStarLite":
        """Cheap copy used to branch simulations (references, several attacks on one maze)."""
        other = object.__new__(DStarLite)
        other.__dict__.update(self.__dict__)
        other.walls = bytearray(self.walls)
        other.g, other.rhs, other.heap = self.g[:], self.rhs[:], self.heap[:]
        other.queued = dict(self.queued)
        other.travelled = self.travelled[:]
        return other
