"""misc/benchmarks/keep_solvable.py on a Stackelberg task: the agents plan without the leader's actions,
and one attack after another sees the task as translated (the attack makes the agent's task in place)."""

from __future__ import annotations

import sys

import pytest

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.core.domain import read_domain
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from conftest import REPO, benchmarks_root
from test_threat_model import stackelberg_tasks

sys.path.insert(0, str(REPO / "misc" / "benchmarks"))
from keep_solvable import attack_once, leader_operators  # noqa: E402
from tasks import domain_file, translate_task  # noqa: E402


@pytest.mark.skipif(not stackelberg_tasks(), reason="the shared Stackelberg benchmarks are not here")
def test_attacks_on_a_stackelberg_task_leave_it_as_translated_and_remove_every_leader_action():
    family, problem = stackelberg_tasks()[0]
    path = benchmarks_root() / "stackelberg-aaai18" / family / problem
    task = translate_task(path)
    info = read_domain(domain_file(path))
    names = [op.name for op in task.operators]
    leaders = leader_operators(task)
    assert leaders and all(names[i].startswith("(fix_") for i in leaders)
    assert not any(name.startswith("(fix_") for i, name in enumerate(names) if i not in leaders)
    oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=1)
    try:
        base = oracle.solve(leaders)
        for k in (1, 2):  # the second attack used to meet the first one's follower task
            removed, report = attack_once(task, info, "window", k, 60.0)
            assert leaders <= removed and len(removed - leaders) == len(report["removed"])
            assert sorted(names[i] for i in removed - leaders) == sorted(report["removed"])
            after = oracle.solve(removed)
            assert after.solved and after.cost >= base.cost  # keep=solvable; the leader's actions never help
        assert [op.name for op in task.operators] == names
    finally:
        oracle.close()



def test_the_scripts_signal_handlers_end_every_planner_call_first(monkeypatch):
    """keep_solvable.py, window_strength.py and exact_speed.py install these: the calls end, then the
    script (an FD search that prints nothing for a while outlives a parent killed without them)."""
    import signal

    import tasks

    ended = []
    monkeypatch.setattr(tasks, "stop_all_calls", lambda: ended.append(True))
    saved = {signum: signal.getsignal(signum) for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        tasks.end_calls_on_signals()
        with pytest.raises(SystemExit) as stopped:
            signal.getsignal(signal.SIGTERM)(signal.SIGTERM, None)
        assert stopped.value.code == 128 + signal.SIGTERM and ended == [True]
        with pytest.raises(KeyboardInterrupt):
            signal.getsignal(signal.SIGINT)(signal.SIGINT, None)
        assert ended == [True, True]
    finally:
        for signum, handler in saved.items():
            signal.signal(signum, handler)
