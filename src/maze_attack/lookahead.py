"""Lookahead attack: plan the walls on a simulated agent, re-plan when the real one surprises.

The agent is deterministic, so an adversary that can run a copy of it knows its whole future walk
and how it answers each wall; it plans the best schedule (schedule.best_schedule) on that model and
follows it. The threat model decides the copy:

* informed        - the agent itself (it knows the agent's current plan);
* agent-heuristic - a D* Lite with the agent's heuristic, shown the same walls and moves (it knows
                    the agent's search and heuristic, not its state);
* blackbox        - a D* Lite with the adversary's own heuristic (Manhattan): a guess.

Before every move the adversary compares its model's prediction with where the agent really
went; on a surprise it moves the model there and re-plans with the walls left. A guessed model
may bet on ties it breaks otherwise than the agent, so the black-box adversary also keeps a
worst-case table (robust.py): when it shows a lengthening that no tie can take away, the model's
move must keep it, else the worst-case best move is made instead. No window table is used: the
lookahead replaces the table's guess of which walls pay off.
"""
from __future__ import annotations

from .attack import AttackResult, drive
from .dstar_lite import DStarLite
from .grid import Grid
from .robust import RobustValues, robust_values
from .schedule import best_schedule
from .threats import ThreatModel


def _grid(agent: DStarLite) -> Grid:
    return Grid(agent.width, len(agent.walls) // agent.width, agent.walls, agent.start, agent.goal)


def agent_model(agent: DStarLite, threat: ThreatModel) -> DStarLite | None:
    """The adversary's simulator of ``agent`` (None: it reads the agent's own plan)."""
    if threat.informed:
        return None
    heuristic = agent.heuristic if threat.adversary_heuristic == "agent" else threat.adversary_heuristic
    model = DStarLite(_grid(agent), heuristic)
    model.travelled = list(agent.travelled)
    return model


def _guarded(tab: RobustValues, c: int, r: int, wall: int | None) -> tuple[bool, int | None]:
    """Keep the model's move (``wall`` now, or None: wait) unless it gives up a length the
    worst case still guarantees; then take the worst-case best. Returns (overridden, wall)."""
    base = tab.dist[c]
    if tab.value(c, r) <= base:
        return False, wall
    mine = tab.wait(c, r) if wall is None else tab.wall_now(c, wall, r)
    if mine > base:
        return False, wall
    best, choice = tab.wait(c, r), None
    for w in tab.moves(c):
        if w != tab.goal and (v := tab.wall_now(c, w, r)) > best:
            best, choice = v, w
    return True, choice


def run_lookahead_attack(agent: DStarLite, threat: ThreatModel, k: int, one_per_step: bool = True,
                         track_predictions: bool = False, guard: bool = True,
                         pre_walls: bool = True) -> AttackResult:
    """Walk ``agent`` (cloned, never modified) to the end under the lookahead adversary.

    ``one_per_step`` keeps the paper's rule of at most one new wall per step. ``guard`` (for a
    guessed model only) vetoes a planned move that gives up a lengthening the worst case over
    the agent's ties still guarantees (robust.RobustValues). ``pre_walls`` lets the plan put a
    wall off the walk a step before walling the next cell (schedule._pre_wall_pair).
    """
    agent = agent.clone()
    initial = int(agent.cost_to_go())
    model = agent_model(agent, threat)
    guard = guard and model is not None and threat.adversary_heuristic != "agent"  # a guessed model
    cache: dict = {}
    placed: list[int] = []
    plan: list[tuple[int, int]] | None = None
    tab: RobustValues | None = None
    predictions = correct = 0
    while agent.start != agent.goal and len(placed) < k:
        sim = agent if model is None else model
        if plan is None:
            plan = list(best_schedule(sim, k - len(placed), one_per_step, pre_walls).walls)
        now = agent.travelled_cost()
        wall = plan[0][1] if plan and plan[0][0] == now else None
        if guard:
            if tab is None:
                tab = robust_values(_grid(agent), agent.walls, agent.goal, one_per_step, cache)
            overridden, wall = _guarded(tab, agent.start, k - len(placed), wall)
            if overridden:
                plan = None
        if wall is not None:
            if plan:
                plan.pop(0)
            if not (wall in (agent.start, agent.goal) or agent.walls[wall]):
                agent.block(wall)
                placed.append(wall)
                tab = None
                if model is not None:
                    model.block(wall)
            if plan and plan[0][0] == now and not one_per_step:
                continue  # a second wall at this step
        guess = sim.next_cell()
        if track_predictions and guess is not None:
            predictions += 1
            correct += guess == agent.next_cell()
        if agent.step() is None:
            break
        if model is not None:
            if guess == agent.start:
                model.step()
            else:
                model.move_to(agent.start, agent.travelled)
                plan = None
    result = drive(agent, initial, placed)
    result.predictions, result.correct_predictions = predictions, correct
    return result
