"""oracle/symbolic_servers.py and symbolic/serve.py: one server answers an attack's symbolic questions.

The answers themselves are checked against FD's searches in test_symbolic.py (every symbolic call of the
oracle goes through a server now); here: one process for many questions, the protocol, and every way a
question ends early (time, CPU, cancel, a crash) ending its server without losing the next question."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time

import pytest

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle import processes, symbolic
from adversarial_translate.adversary.oracle.fd_search import SKIPPED, TIMEOUT, Oracle
from adversarial_translate.adversary.oracle.planner_config import SYMBOLIC, from_text
from adversarial_translate.adversary.oracle.render import SASText
from adversarial_translate.adversary.oracle.symbolic_servers import SymbolicServers
from adversarial_translate.errors import code

pytestmark = pytest.mark.skipif(not symbolic.available(), reason="dd with CUDD is not installed")

from conftest import AIR_CARGO, DOMAIN, benchmarks_root, translate  # noqa: E402


@pytest.fixture
def started(monkeypatch):
    """The commands of every process the oracle starts."""
    commands: list[list[str]] = []
    start = processes.LIVE.start

    def counting(cmd, cpu_limit=None):
        commands.append(list(cmd))
        return start(cmd, cpu_limit)

    monkeypatch.setattr(processes.LIVE, "start", counting)
    return commands


def test_one_server_answers_every_question_in_turn(started):
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    oracle = Oracle(task, from_text(SYMBOLIC), Budget(120), jobs=1)
    reference = Oracle(task, from_text("astar(blind())"), Budget(120), jobs=1)
    try:
        base = oracle.solve()
        questions = [frozenset([op]) for op in base.plan] + [frozenset(base.plan[:2])]
        answers = oracle.solve_many(questions)
        assert base.solved and base.cost == reference.solve().cost
        for removed, got in zip(questions, answers):
            want = reference.solve(removed)
            assert (got.status, got.cost) == (want.status, want.cost), removed
            assert not set(got.plan) & removed
    finally:
        oracle.close()
        reference.close()
    servers = [cmd for cmd in started if "--serve" in cmd]
    assert len(servers) == 1 and not processes.LIVE.processes


def test_the_protocol_on_a_good_and_a_bad_task(tmp_path):
    command = [*symbolic.command(), "--serve", "--layers", str(tmp_path / "layers")]
    text = SASText(translate(DOMAIN, AIR_CARGO / "p04.pddl")).render()
    requests = [{"removed": [], "bound": None, "plan_file": str(tmp_path / "a"), "cpu_limit": 60},
                {"removed": [], "bound": 1, "plan_file": str(tmp_path / "b"), "cpu_limit": None}]
    stdin = f"{len(text)}\n{text}" + "".join(json.dumps(r) + "\n" for r in requests)
    out = subprocess.run(command, input=stdin, capture_output=True, text=True, timeout=120)
    replies = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    assert out.returncode == 0 and replies[0]["ready"]
    assert replies[1]["code"] == code("SUCCESS") and (tmp_path / "a").read_text().endswith("(general cost)\n")
    assert replies[2]["code"] == code("SEARCH_UNSOLVABLE_WITHIN_BOUND") and not (tmp_path / "b").exists()
    assert "f = " in out.stdout and replies[2]["cpu"] >= replies[1]["cpu"] > 0
    bad = subprocess.run(command, input="5\nhello", capture_output=True, text=True, timeout=60)
    assert bad.returncode == code("SEARCH_INPUT_ERROR")
    assert json.loads(bad.stdout.splitlines()[-1])["code"] == code("SEARCH_INPUT_ERROR")


FAKE = {  # servers that misbehave: silent after the task, dying on the first question
    "silent": "import sys, time; sys.stdin.readline(); print('{\"ready\": true}', flush=True); time.sleep(60)",
    "dying": "import sys; sys.stdin.readline(); print('{\"ready\": true}', flush=True); sys.stdin.readline();"
             " sys.stderr.write('boom'); sys.exit(3)",
    "slow-reader": "import sys, time; time.sleep(3); sys.stdin.read()",  # a server still starting: reads late
}


@pytest.mark.parametrize("limit, cancel_after, want", [(0.2, None, "timeout"), (None, 0.3, "stopped")])
def test_a_question_out_of_time_or_stopped_ends_its_server(limit, cancel_after, want):
    servers = SymbolicServers([sys.executable, "-c", FAKE["silent"]], "task")
    cancel = threading.Event()
    if cancel_after is not None:
        threading.Timer(cancel_after, cancel.set).start()
    started = time.monotonic()
    run = servers.ask(frozenset(), None, "plan", limit, cancel)
    assert time.monotonic() - started < 5
    assert run.exit_code is None and run.stopped == (want == "stopped")
    assert servers.live_cpu() == 0 and not servers._live and not processes.LIVE.processes


def test_a_question_stopped_while_its_server_is_still_reading_the_task_ends_at_once():
    """A race's loser stopped while its server has not yet read the task (4 MB here, far more than a pipe
    holds) ends within the flag's poll, not once the server has read it all."""
    servers = SymbolicServers([sys.executable, "-c", FAKE["slow-reader"]], "x" * 4_000_000)
    cancel = threading.Event()
    threading.Timer(0.2, cancel.set).start()
    started = time.monotonic()
    run = servers.ask(frozenset(), None, "plan", None, cancel)
    assert time.monotonic() - started < 1.5
    assert run.exit_code is None and run.stopped
    assert not servers._live and not processes.LIVE.processes


def test_a_server_that_dies_in_a_question_gives_its_exit_code_and_last_words():
    servers = SymbolicServers([sys.executable, "-c", FAKE["dying"]], "task")
    run = servers.ask(frozenset([1]), 5, "plan", 30)
    assert (run.exit_code, run.stderr) == (3, "boom") and not servers._live
    again = servers.ask(frozenset(), None, "plan", 30)  # the next question starts another
    assert again.exit_code == 3


def test_a_cpu_limit_ends_the_question_as_a_timeout_and_the_same_server_answers_the_next(started):
    """The searches stop themselves at the question's CPU deadline: FD's out-of-time answer, and the server
    stays up for the next question (SIGXCPU, a second later, is a backstop)."""
    root = benchmarks_root()
    problem = None if root is None else root / "floortile-opt14-strips" / "p01-6-5-2.pddl"
    if problem is None or not problem.is_file():
        pytest.skip("needs floortile-opt14-strips in the benchmarks")
    task = translate(problem.parent / "domain.pddl", problem)
    oracle = Oracle(task, from_text(SYMBOLIC), Budget(120), jobs=1)
    try:
        started_at = time.monotonic()
        result = oracle.solve(cpu_limit=1)
        assert result.status == TIMEOUT and time.monotonic() - started_at < 20
        assert len(oracle._servers._idle) == 1  # it answered and waits
        assert oracle.solve(frozenset([0]), cpu_limit=1).status == TIMEOUT
        stopped = threading.Event()
        stopped.set()
        assert oracle.solve(frozenset([1]), cancel=stopped).status == SKIPPED
    finally:
        oracle.close()
    assert len([cmd for cmd in started if "--serve" in cmd]) == 1
    assert not processes.LIVE.processes


def test_the_budget_counts_the_cpu_of_servers_still_up():
    task = translate(DOMAIN, AIR_CARGO / "p04.pddl")
    budget = Budget(120)
    oracle = Oracle(task, from_text(SYMBOLIC), budget, jobs=1)
    try:
        assert oracle.solve().solved
        assert oracle._servers.live_cpu() > 0 and budget.cpu_sources
    finally:
        oracle.close()
    assert oracle._servers.live_cpu() == 0
