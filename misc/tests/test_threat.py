"""threat=agent-heuristic: reading the agent's search and heuristic from FD's options."""

from adversarial_translate.adversary.core.splitting import UnbalancedError, split_top_level
from adversarial_translate.adversary.windows.threat import agent_model

import pytest


def test_split_top_level_keeps_brackets_and_quotes_whole():
    assert split_top_level("a=1,b=f(1,2),c=[x, y]") == ["a=1", "b=f(1,2)", "c=[x, y]"]
    assert split_top_level('p="x, y",q=1', unquote=True) == ["p=x, y", "q=1"]
    assert split_top_level('p="x, y",q=1') == ['p="x, y"', "q=1"]
    with pytest.raises(UnbalancedError):
        split_top_level("a=f(1,2", strict=True)
    assert split_top_level("hff, hcea], preferred=[hff])") == ["hff", " hcea], preferred=[hff])"]


def test_agent_model_follows_evaluator_names():
    options = ["--evaluator", "hff=ff()", "--evaluator", "hcea=cea()",
               "--search", "lazy_greedy([hff, hcea], preferred=[hff, hcea])"]
    assert agent_model(options) == ("gbfs", "ff")
    assert agent_model(["--search", "astar(add())"]) == ("astar", "add")
    assert agent_model(["--search", "let(h, ff(), eager_greedy([h]))"]) == ("gbfs", "ff")


def test_agent_model_says_why_not():
    algorithm, why = agent_model(["--search", "astar(lmcut())"])
    assert algorithm is None and "lmcut" in why
    assert agent_model([]) == (None, "no --search in the agent's options")
