"""The execution loop: the agent plans, steps, re-plans when its next operator was removed; the
adversary acts before each step. It ends at the goal, when the agent finds no plan, at the step
limit, or when the time budget is spent."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable

from fast_downward.translate.sas_tasks import SASTask

from ...resources import available_cores
from .. import threat_model
from ..core.budget import Budget
from ..core.domain import DomainInfo
from ..core.removal import RemovalModel
from ..core.spec import AdversarySpec
from ..oracle.fd_search import UNSOLVABLE, PlanResult
from ..static_facts import PddlFiles
from .adversary import Adversary, OnlineAdversary
from .agent import Agent, agent_config
from ..windows.estimate import RelaxedEstimate
from .table_adversary import TableAdversary
from .tables import OnlineBuildParameters, online_table
from .prediction import AgentModel, Predictor, model_planner
from .world import State, World

GOAL, UNSOLVABLE_HERE, GAVE_UP, STEP_LIMIT, OUT_OF_TIME, OUT_OF_MEMORY = (
    "goal", "unsolvable", "gave-up", "step-limit", "out-of-time", "out-of-memory")
# how a run ended -> FD's exit code name (the agent's search ends the same way)
EXIT_CODE_NAMES = {GOAL: "SUCCESS", UNSOLVABLE_HERE: "SEARCH_UNSOLVABLE", GAVE_UP: "SEARCH_UNSOLVED_INCOMPLETE",
                   STEP_LIMIT: "SEARCH_UNSOLVED_INCOMPLETE", OUT_OF_TIME: "SEARCH_OUT_OF_TIME",
                   OUT_OF_MEMORY: "SEARCH_OUT_OF_MEMORY"}
_ENDING_BY_STATUS = {UNSOLVABLE: UNSOLVABLE_HERE, "timeout": OUT_OF_TIME, "skipped": OUT_OF_TIME,
                     "out-of-memory": OUT_OF_MEMORY}


@dataclass
class Replan:
    step: int
    status: str
    cost: float | None
    seconds: float

    def as_json(self) -> dict[str, Any]:
        return {"step": self.step, "status": self.status, "cost": self.cost, "seconds": round(self.seconds, 4)}


@dataclass
class Intervention:
    step: int
    units: tuple[int, ...]
    predicted_cost: float
    replan: Replan | None = None


@dataclass
class OnlineRun:
    """What happened: the operators applied, the removals, the agent's plans and how it ended."""

    model: RemovalModel
    world: World
    trajectory: list[int] = field(default_factory=list)
    interventions: list[Intervention] = field(default_factory=list)
    replans: list[Replan] = field(default_factory=list)
    ending: str = GOAL
    base_cost: float | None = None
    spent: int = 0
    adversary_seconds: float = 0.0
    agent_seconds: float = 0.0
    evaluations: int = 0
    relaxed_dead_ends: int = 0
    prediction_hits: int = 0
    prediction_misses: int = 0
    seconds: float = 0.0
    final_state: State | None = None  # where the agent stood when the run ended
    notes: list[str] = field(default_factory=list)
    table_source: str | None = None  # strategy=table: which online window table
    table_matches: int | None = None

    @property
    def removed_units(self) -> list[int]:
        return [u for intervention in self.interventions for u in intervention.units]

    @property
    def executed_cost(self) -> int:
        return self.world.plan_cost(tuple(self.trajectory))


def _whole(cost: float | None) -> float | int | None:
    """FD's plan costs are integers; the plan file's text gives floats."""
    return int(cost) if cost is not None and float(cost).is_integer() else cost


def _ending(result: PlanResult) -> str:
    return _ENDING_BY_STATUS.get(result.status, GAVE_UP)


def run_online(task: SASTask, spec: AdversarySpec, budget: Budget, agent_search: list[str],
               agent_time_cap: float | None = None, log: Callable[[str], None] = print,
               pddl: PddlFiles | None = None, domain: DomainInfo | None = None) -> OnlineRun:
    """Execute the agent's plans on `task` (a Stackelberg task becomes its follower task, in place)
    against the online adversary that `spec` describes."""
    start = time.monotonic()
    options = spec.options
    config = agent_config(agent_search)
    model = threat_model.build(task, spec, pddl)
    world = World(task)
    primary, fallback = model_planner(options["threat"], config, options)
    agent = Agent(task, config, budget, agent_time_cap)
    agent_model = AgentModel(task, primary, fallback, budget, options.get("jobs"), options.get("planner-time"))
    predictor = Predictor(options["threat"], agent_model)
    run = OnlineRun(model, world)
    adversary = _adversary(task, spec, world, model, predictor, agent_model, budget, domain, log, run)
    try:
        _execute(run, world, agent, adversary, budget, options["steps"], log)
    finally:
        agent.close()
        agent_model.close()
    run.adversary_seconds, run.agent_seconds = adversary.seconds, agent.seconds
    run.evaluations, run.relaxed_dead_ends = adversary.evaluations, adversary.relaxed_dead_ends
    run.table_matches = getattr(adversary, "matches", None)
    run.prediction_hits, run.prediction_misses = predictor.hits, predictor.misses
    run.seconds = time.monotonic() - start
    return run


def _adversary(task: SASTask, spec: AdversarySpec, world: World, model: RemovalModel, predictor: Predictor,
               agent_model: AgentModel, budget: Budget, domain: DomainInfo | None, log: Callable[[str], None],
               run: OnlineRun) -> Adversary:
    """The strategy the SPEC asks for (strategy=table loads or builds its online window table first)."""
    options, estimate = spec.options, RelaxedEstimate(world.view)
    if options["strategy"] == "table":
        table, notes = online_table(task, domain, OnlineBuildParameters(), budget, log, options.get("table"))
        run.notes += notes
        run.table_source = table.source
        return TableAdversary(world, model, predictor, agent_model, table, estimate, world.initial)
    return OnlineAdversary(world, model, predictor, agent_model, options["horizon"], options["depth"],
                           options.get("jobs") or available_cores(), prefer_late=options["threat"] != "blackbox",
                           estimate=estimate, simulate=options["simulate"],
                           affordable_searches=lambda: _affordable_searches(budget, run))


# Share of the time left that a fresh plan's whole scan may take (estimated from the agent's searches).
SCAN_SHARE = 0.25


def _affordable_searches(budget: Budget, run: OnlineRun) -> float:
    """How many searches like the agent's so far fit in SCAN_SHARE of the time left (unlimited: all)."""
    remaining = budget.remaining()
    timed = [replan.seconds for replan in run.replans if replan.seconds > 0]
    if remaining is None or not timed:
        return math.inf
    return SCAN_SHARE * remaining / (sum(timed) / len(timed))


def _plan(run: OnlineRun, agent: Agent, state: State, removed: frozenset[int],
          log: Callable[[str], None]) -> PlanResult:
    result = agent.plan(state, removed)
    run.replans.append(Replan(len(run.trajectory), result.status, _whole(result.cost), result.time_s))
    log(f"Adversary online: step {len(run.trajectory)}: the agent plans: {result.status}"
        + (f", cost {result.cost:g}" if result.solved else ""))
    return result


def _execute(run: OnlineRun, world: World, agent: Agent, adversary: Adversary,
             budget: Budget, max_steps: int, log: Callable[[str], None]) -> None:
    model, state, removed = run.model, world.initial, frozenset()
    run.final_state = state
    result = _plan(run, agent, state, removed, log)
    if not result.solved:
        run.ending = _ending(result)
        return
    run.base_cost, plan = _whole(result.cost), list(result.plan)
    while not world.is_goal(state):
        if len(run.trajectory) >= max_steps:
            run.ending = STEP_LIMIT
            return
        if budget.expired():
            run.ending = OUT_OF_TIME
            return
        if model.budget - run.spent > 0 and plan:
            choice = adversary.decide(state, removed, run.spent, tuple(plan))
            if choice is not None:
                intervention = Intervention(len(run.trajectory), choice.units, run.executed_cost + choice.value)
                run.interventions.append(intervention)
                run.spent += model.cost_of(choice.units)
                removed = removed | model.operators_of(choice.units)
                adversary.forget()
                log(f"Adversary online: step {len(run.trajectory)}: removes "
                    f"{', '.join(model.units[u].name for u in choice.units)} "
                    f"(predicted executed cost {intervention.predicted_cost:g})")
        if not plan or plan[0] in removed:
            result = _plan(run, agent, state, removed, log)
            if run.interventions and run.interventions[-1].step == len(run.trajectory):
                run.interventions[-1].replan = run.replans[-1]
            if not result.solved:
                run.ending = _ending(result)
                return
            plan = list(result.plan)
            if not plan:
                break
        op = plan.pop(0)
        state = world.apply(op, state)
        run.final_state = state
        run.trajectory.append(op)
        adversary.observe(op, state)
    run.ending = GOAL
