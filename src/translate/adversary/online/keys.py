"""The SPEC keys of `mode=online`, besides the common and the threat-model keys."""

from __future__ import annotations

from ..core.spec import Key, choice, positive_int, text_value
from ..oracle.session import PLANNING_KEYS

THREATS = ("informed", "agent-heuristic", "blackbox")
DEFAULT_STEPS = 10000
DEFAULT_HORIZON = 20
DEFAULT_SIMULATE = 8

OWN_KEYS: tuple[Key, ...] = (
    Key("threat", choice(*THREATS), "informed",
        "what the adversary knows: informed (the agent's current plan), agent-heuristic (the agent's search "
        "and heuristic: it predicts the plan itself), blackbox (only states and the operators applied)"),
    Key("strategy", choice("lookahead", "table"), "lookahead",
        "lookahead: simulate the agent's re-plans along its predicted plan; table: the paper's blackbox, "
        "remove the next operator when the window of the agent's last steps is in an online window table"),
    Key("table", text_value, None, "strategy=table: an online window table (default: shipped, cached or built now)"),
    Key("steps", positive_int, DEFAULT_STEPS, "the most operators the agent applies before the run stops"),
    Key("horizon", positive_int, DEFAULT_HORIZON,
        f"how many steps of the predicted plan the adversary looks ahead (default {DEFAULT_HORIZON}; each is a "
        "simulated re-plan per unit, cached as the agent walks on)"),
    Key("simulate", positive_int, DEFAULT_SIMULATE,
        "candidate removals per decision whose re-plan is simulated with a search, the best by h^FF "
        f"(default {DEFAULT_SIMULATE}; relaxed dead ends need none)"),
    Key("depth", positive_int, 2,
        "removals chained at one step: block the agent's next operator, then the one it turns to, ..."),
)
# blackbox's own planner: the planning keys
ONLINE_KEYS: tuple[Key, ...] = (*OWN_KEYS, *PLANNING_KEYS)
