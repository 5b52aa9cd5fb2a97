"""Online window-heuristic (paper Algorithm 3) against a moving D* Lite agent."""
from __future__ import annotations

from dataclasses import dataclass, field

from .dstar_lite import INF, DStarLite
from .table import WindowTable
from .threats import Predictor


@dataclass
class AttackResult:
    """Outcome of one run: ``cost`` is the travelled length, None if the goal became unreachable."""

    initial_cost: int
    cost: int | None
    walls: list[int] = field(default_factory=list)
    path: list[int] = field(default_factory=list)
    predictions: int = 0
    correct_predictions: int = 0

    @property
    def success(self) -> bool:
        return self.cost is None or self.cost > self.initial_cost

    @property
    def increase(self) -> int | None:
        return None if self.cost is None else self.cost - self.initial_cost


def drive(agent: DStarLite, initial_cost: int, walls: list[int]) -> AttackResult:
    """Let the agent walk to the goal with no further changes and package the outcome."""
    if agent.cost_to_go() == INF:
        return AttackResult(initial_cost, None, walls, agent.travelled)
    cost = agent.travelled_cost() + int(agent.cost_to_go())
    return AttackResult(initial_cost, cost, walls, agent.travelled + (agent.planned_path() or [])[1:])


def run_online_attack(agent: DStarLite, predict: Predictor, table: WindowTable | None, k: int,
                      track_predictions: bool = False) -> AttackResult:
    """Each step: predict S_next, and if the window around it is in the table, wall it.

    ``agent`` is cloned, never modified. ``table=None`` matches every window (the no-table
    ablation). The wall never goes on the agent's cell or the goal; at most one per step.
    """
    agent = agent.clone()
    initial = int(agent.cost_to_go())
    placed: list[int] = []
    predictions = correct = 0
    width, height = agent.width, len(agent.walls) // agent.width
    while agent.start != agent.goal and len(placed) < k:
        cell = predict(agent)
        if track_predictions and cell is not None:
            predictions += 1
            correct += cell == agent.next_cell()
        if (cell is not None and cell != agent.goal and cell != agent.start and not agent.walls[cell]
                and (table is None or table.matches(table.window_at(agent.walls, width, height, cell, agent.start)))):
            agent.block(cell)
            placed.append(cell)
        if agent.step() is None:
            break
    result = drive(agent, initial, placed)
    result.predictions, result.correct_predictions = predictions, correct
    return result
