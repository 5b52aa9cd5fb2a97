"""Online window tables: the damaging steps of an executing agent (against blind search from each
state, which is exact), the table built from them, the shipped tables, and strategy=table using one."""

import json
import math
import subprocess
import sys

from adversarial_translate.adversary.attack import parse
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.core.domain import read_domain
from adversarial_translate.adversary.online import loop
from adversarial_translate.adversary.online.tables import (SHIPPED_ONLINE, OnlineBuildParameters,
                                                            build_online_table, damaging_steps)
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.windows.table import load, save
from adversarial_translate.adversary.windows.task_search import trace
from adversarial_translate.adversary.windows.task_view import TaskView
from adversarial_translate.adversary.windows.training import TrainingTask
from conftest import AIR_CARGO, DOMAIN, REPO, translate

TASKS = REPO / "misc" / "tests" / "tasks"
ROADS_DOMAIN, ROADS = TASKS / "roads-domain.pddl", TASKS / "roads.pddl"
EXACT = OnlineBuildParameters(planner="astar(blind())", window=3, jobs=1)


def test_damaging_steps_are_those_where_blocking_the_next_operator_raises_the_cost_to_go():
    for domain, problem in ((ROADS_DOMAIN, ROADS), (DOMAIN, AIR_CARGO / "p02.pddl")):
        task = translate(domain, problem)
        found = damaging_steps(TrainingTask("t", task), EXACT, Budget(None))
        oracle = Oracle(task, from_text("astar(blind())"), Budget(None), jobs=1)
        try:
            plan = oracle.solve().plan
            view = TaskView(task)
            states = trace(view, plan)
            expected = []
            for t, op in enumerate(plan):
                rest = sum(view.cost(o) for o in plan[t:])
                answer = oracle.solve(frozenset({op}), initial=states[t])
                damage = math.inf if answer.unsolvable else answer.cost - rest
                if damage > 0:
                    expected.append((view.schemas[op], damage))
        finally:
            oracle.close()
        assert [(w.ops[-1], d) for w, d in found] == expected and expected


def test_a_built_table_counts_windows_and_says_it_is_online(tmp_path):
    task = translate(ROADS_DOMAIN, ROADS)
    table = build_online_table([TrainingTask("a", task), TrainingTask("b", task)], 2, read_domain(ROADS_DOMAIN),
                               EXACT, Budget(None))
    assert table.parameters["kind"] == "online" and table.stats["tasks_used"] == 2
    assert table.entries and all(entry.count == 2 for entry in table.entries)  # the same task twice
    save(table, tmp_path / "t.json")
    assert load(tmp_path / "t.json").entries[0].key == table.entries[0].key


def test_strategy_table_removes_when_the_window_matches(tmp_path):
    task = translate(ROADS_DOMAIN, ROADS)
    table = build_online_table([TrainingTask("a", task)], 1, read_domain(ROADS_DOMAIN), EXACT, Budget(None))
    save(table, tmp_path / "roads-online.json")
    spec = parse(f"k=2,mode=online,threat=blackbox,strategy=table,table={tmp_path / 'roads-online.json'},"
                 "planner=astar(blind())")
    run = loop.run_online(translate(ROADS_DOMAIN, ROADS), spec, Budget(None), ["--search", "astar(lmcut())"],
                          log=lambda line: None, domain=read_domain(ROADS_DOMAIN))
    assert run.table_source.endswith("roads-online.json") and run.table_matches >= 1
    assert run.interventions and run.ending == loop.GOAL and run.executed_cost > run.base_cost


def test_the_shipped_online_tables_load_and_are_online():
    tables = sorted(SHIPPED_ONLINE.glob("*.json"))
    assert len(tables) >= 8
    for path in tables:
        table = load(path)
        assert table.parameters["kind"] == "online" and table.window_size == 3, path.name


def test_build_window_table_online_writes_an_online_table(tmp_path):
    out = tmp_path / "online.json"
    done = subprocess.run([sys.executable, str(REPO / "build-window-table.py"), "--online", "--domain", str(DOMAIN),
                           "--derive-from", str(AIR_CARGO / "p02.pddl"), "--out", str(out), "--tasks", "4",
                           "--quiet"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    data = json.loads(out.read_text())
    assert data["parameters"]["kind"] == "online" and data["parameters"]["planner"] == "lama-first"
    assert "online table:" in done.stderr
