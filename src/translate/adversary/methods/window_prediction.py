"""select=damage's prediction: whose search predicts the agent's plan, and its caps.

threat=agent-heuristic: the agent's own search, uncapped. threat=auto: the agent's own search when it
is satisficing and answers the unattacked task within AGENT_CAP_S CPU seconds, else the planner keys
(by default the exact methods' race of lmcut, ipdb and blind, PRIMARY_CAP_S CPU seconds a call), then
lama-first.
"""

from __future__ import annotations

from ..core.method import AttackContext
from ..oracle import planner_config
from ..oracle.fd_search import DEFINITIVE
from ..oracle.planner_config import PlannerConfig
from ..oracle.session import PlanningSession

PRIMARY_CAP_S = 2.0  # CPU seconds per call for the optimal prediction before lama-first takes over (as in table builds)
AGENT_CAP_S = 4.0  # CPU seconds per call for the agent's own search under threat=auto before lama-first takes over
AGENT = "agent"  # the name of the planner that is the agent's own search


def prediction_threat(options: dict) -> str:
    """Whose search predicts the agent's plan when asked for one (threat=agent-heuristic or blackbox);
    threat=auto decides with the agent's first answer (agent_first)."""
    return "agent-heuristic" if options.get("threat") == "agent-heuristic" else "blackbox"


def agent_predicts(context: AttackContext) -> bool:
    """Whether threat=auto asks the agent's own search first: a satisficing agent search is known and
    no planner keys are given."""
    options = context.spec.options
    args = tuple(context.agent_search)
    if options.get("threat", "auto") != "auto" or "--search" not in args:
        return False
    if options.get("planner") or options.get("planner-alias") or options.get("planner-time"):
        return False
    return not planner_config.is_optimal(args)


def agent_planner(context: AttackContext) -> PlannerConfig | None:
    """The agent's own search as a planner, when the driver passed one on."""
    args = tuple(context.agent_search)
    return PlannerConfig(AGENT, args, optimal=planner_config.is_optimal(args)) if "--search" in args else None


def agent_first(context: AttackContext) -> PlanningSession | None:
    """threat=auto, a satisficing agent search known and no planner keys: the agent's own session, if
    it answers the unattacked task within AGENT_CAP_S CPU seconds (its answer stays in the cache).

    Against a satisficing agent an optimal prediction aims at the wrong plan: under keep=solvable with
    the paper's agent (lazy greedy, h^FF and h^cea), its own predictions raised barman p435-1 k=1 from
    63 to 81 where the optimal race's reached 62, and data-network p03 to 131-138 where it reached
    101-133. Where the agent is slow (floortile: no plan in 8 s) the race predicts instead, as before.
    An optimal agent's plans are what the race predicts already."""
    if not agent_predicts(context):
        return None
    options = context.spec.options
    args = tuple(context.agent_search)
    _, fallback = planner_config.from_options(options)  # fallback=none: the agent uncapped
    session = PlanningSession(context.task, PlannerConfig(AGENT, args, optimal=False), fallback, context.budget,
                              jobs=options.get("jobs"), log=context.log, primary_cap=AGENT_CAP_S)
    first = session.oracle.solve(frozenset(), cpu_limit=AGENT_CAP_S)  # cached: session.plan() reuses it
    if first.status in DEFINITIVE:
        return session
    session.close()
    context.log(f"Adversary threat=auto: the agent's search gave no answer within {AGENT_CAP_S:g} CPU s "
                "on the unattacked task; the planner keys predict its plans")
    return None


def prediction_session(context: AttackContext) -> PlanningSession:
    """The planner that predicts the agent's plan: the agent's own search under threat=agent-heuristic
    (uncapped); else the planner keys, falling back to lama-first, the primary with at most
    PRIMARY_CAP_S of CPU per call unless planner-time= says otherwise. Without planner keys the exact
    methods' portfolio races on the first plan (on tetris p03-4 blind answers in a tenth of lmcut's
    time, and its re-plans finish where lmcut's are cut off). An optimal plan is the better guess (on
    tetris, lama-first's plans cost three times the optimum and breaking them costs the agent nothing);
    where the optimal search is slow (barman), the cap keeps the attack fast."""
    agent = agent_first(context)
    if agent is not None:
        return agent
    options = context.spec.options
    primary, fallback = planner_config.from_options(options)
    cap = options.get("planner-time")
    primary_cap = None if cap else PRIMARY_CAP_S
    if not (cap or options.get("planner") or options.get("planner-alias")):
        primary = planner_config.optimal_planner(planner_config.AUTO)  # lmcut, ipdb and blind race once
    agent = agent_planner(context)
    if agent is not None and prediction_threat(options) == "agent-heuristic":
        primary = agent
        fallback = fallback or planner_config.from_text(planner_config.DEFAULT_FALLBACK)
        primary_cap = None  # the agent's own plans are the prediction: no cap takes them away
    return PlanningSession(context.task, primary, fallback, context.budget, jobs=options.get("jobs"),
                           call_time_cap=cap, log=context.log, primary_cap=primary_cap)
