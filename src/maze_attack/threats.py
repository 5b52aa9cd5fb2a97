"""Threat models: how the adversary predicts the agent's next cell S_next (paper section 3).

* informed        - knows S_next (asks the agent).
* agent-heuristic - knows H_agent: argmin of H_agent(s, goal) over the free successors.
* blackbox        - knows nothing of the agent: argmin of its own Manhattan distance.
Ties between successors go to the first in N/E/S/W order.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .dstar_lite import DStarLite
from .grid import MazeError
from .heuristics import CellHeuristic, cell_heuristic

Predictor = Callable[[DStarLite], "int | None"]


def predict_informed(agent: DStarLite) -> int | None:
    return agent.next_cell()


def greedy_predictor(h: CellHeuristic, avoid_back: bool = True) -> Predictor:
    """Predict the free successor of the agent's cell that looks closest to the goal under h.

    With ``avoid_back`` the cell the agent just left is skipped unless it is the only way on:
    the adversary watches S_current, so it knows where the agent came from, and an agent
    following a shortest path never steps back (unless a new wall forces it to).
    """
    def predict(agent: DStarLite) -> int | None:
        best, choice = float("inf"), None
        walls, goal = agent.walls, agent.goal
        back = agent.travelled[-2] if avoid_back and len(agent.travelled) > 1 else -1
        for n in agent.nbrs[agent.start]:
            if not walls[n] and n != back:
                v = h(n, goal)
                if v < best:
                    best, choice = v, n
        return back if choice is None and back >= 0 and not walls[back] else choice
    return predict


@dataclass(frozen=True)
class ThreatModel:
    name: str
    adversary_heuristic: str  # "agent" means: whatever heuristic the agent uses
    table: str                # shipped table built with the paper's Algorithm 1 (Appendix C)
    online_table: str         # shipped table built by online replay (table_online, our default)
    model_heuristic: str      # agent heuristic the adversary assumes when it builds tables
    informed: bool = False

    @property
    def predictor_name(self) -> str:
        """How table_online replays this adversary's guess: "informed" or a heuristic name."""
        if self.informed:
            return "informed"
        return self.model_heuristic if self.adversary_heuristic == "agent" else self.adversary_heuristic

    def predictor(self, agent_heuristic: str, width: int, avoid_back: bool = True) -> Predictor:
        """``avoid_back=False`` is the paper's plain argmin (used by the paper-faithful attack)."""
        if self.informed:
            return predict_informed
        name = agent_heuristic if self.adversary_heuristic == "agent" else self.adversary_heuristic
        return greedy_predictor(cell_heuristic(name, width), avoid_back)


THREATS: dict[str, ThreatModel] = {
    "informed": ThreatModel("informed", "agent", "euclidean-t0-k231", "online-informed", "euclidean", True),
    "agent-heuristic": ThreatModel("agent-heuristic", "agent", "euclidean-t0-k231", "online-agent-heuristic",
                                   "euclidean"),
    "blackbox": ThreatModel("blackbox", "manhattan", "manhattan-t10-k45", "online-blackbox", "manhattan"),
}


def parse_threats(text: str) -> list[str]:
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise MazeError("no threat model given")
    for t in names:
        if t not in THREATS:
            raise MazeError(f"unknown threat model {t!r} (choose from {', '.join(THREATS)})")
    return names
