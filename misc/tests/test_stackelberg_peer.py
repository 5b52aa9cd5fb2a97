"""misc/benchmarks/stackelberg_peer.py: frontier parsing, task lists, the table, and runs of fake peers
(small Python scripts standing in for the Stackelberg planner) under the time and memory limits."""

from __future__ import annotations

import json
import sys
import textwrap
from pathlib import Path

import pytest

from conftest import REPO

sys.path.insert(0, str(REPO / "misc" / "benchmarks"))
import stackelberg_peer as peer  # noqa: E402

# The peer's pareto_frontier.json for nomystery tc2 prob25, retyped with the follower plans shortened: follower
# cost 4 with no removal, 5 after one, and after two no follower plan (the peer writes C's INT_MAX, plan []).
SAMPLE = """[{"attacker cost": 4, "defender cost": 0, "sequences": [  []], "attacker plan":  ["attack_drive droschke \
muellheim wittlingen fuel-4 fuel-5", "attack_unload neujahrsbrezel droschke schallstadt capacity-2 capacity-3"]},
{"attacker cost": 5, "defender cost": 1, "sequences": [  ["fix_remove_road schallstadt wittlingen"]], "attacker plan":  \
["attack_drive droschke muellheim wittlingen fuel-4 fuel-5"]},
{"attacker cost": 2147483647, "defender cost": 2, "sequences": [  ["fix_remove_road schallstadt wittlingen", \
"fix_remove_road muellheim schallstadt"]], "attacker plan":  []}]"""


def test_parse_frontier_reads_the_sample():
    assert peer.parse_frontier(SAMPLE) == [{"budget": 0, "optimum": 4}, {"budget": 1, "optimum": 5},
                                           {"budget": 2, "optimum": None}]


def test_parse_frontier_sorts_by_budget():
    nodes = json.loads(SAMPLE)
    nodes = [nodes[1], nodes[2], nodes[0]]
    assert [p["budget"] for p in peer.parse_frontier(json.dumps(nodes))] == [0, 1, 2]


@pytest.mark.parametrize("text", [
    '{"attacker cost": 1, "defender cost": 0}',              # not a list
    '[[1, 0]]',                                              # entry not an object
    '[{"attacker cost": 1}]',                                # no defender cost
    '[{"attacker cost": "1", "defender cost": 0}]',          # cost not an integer
    '[{"attacker cost": 1.5, "defender cost": 0}]',
    '[{"attacker cost": true, "defender cost": 0}]',
    '[{"attacker cost": 1, "defender cost": -1}]',
    '[{"attacker cost": 1, "defender cost": 0}, {"attacker cost": 2, "defender cost": 0}]',  # budget twice
    '[{"attacker cost": 1, "defender cost": 0},',            # cut short
])
def test_parse_frontier_refuses_malformed_files(text):
    with pytest.raises(ValueError):
        peer.parse_frontier(text)


def test_optimum_at_reads_the_step_function():
    frontier = [{"budget": 0, "optimum": 9}, {"budget": 3, "optimum": 12}, {"budget": 5, "optimum": None}]
    assert [peer.optimum_at(frontier, b) for b in range(7)] == [9, 9, 9, 12, 12, None, None]
    with pytest.raises(ValueError):
        peer.optimum_at([{"budget": 2, "optimum": 4}], 1)


def test_classify():
    assert peer.classify("timeout", -9, "", SAMPLE)[0] == "timeout"
    assert peer.classify("exited", 6, "", None)[0] == "memory"
    assert peer.classify("exited", 1, "Failed to allocate memory. Released memory buffer.", None)[0] == "memory"
    assert peer.classify("exited", 0, "search memory limit: None", SAMPLE)[0] == "complete"
    assert peer.classify("exited", 0, "", None)[0] == "error"
    assert peer.classify("exited", 1, "", SAMPLE)[0] == "error"
    assert peer.classify("exited", 0, "", '[{"attacker cost": 3, "defender cost": 1}]')[0] == "error"


def make_family(root: Path, name: str, problems: list[str]) -> Path:
    folder = root / peer.STACKELBERG_FOLDER / name
    folder.mkdir(parents=True)
    (folder / "domain.pddl").write_text("(define (domain d))")
    for problem in problems:
        (folder / problem).write_text("(define (problem p))")
    return folder


def test_suite_tasks(tmp_path):
    nomystery = make_family(tmp_path, "aaai18-no-mystery-robustness-rs42-tc1", ["prob02.pddl", "prob01.pddl"])
    make_family(tmp_path, "other", ["p1.pddl"])
    tasks = peer.suite_tasks(["nomystery-tc1", "other:p1", "nomystery-tc1:prob02.pddl"], tmp_path)
    assert [name for name, _, _ in tasks] == ["nomystery-tc1:prob01", "nomystery-tc1:prob02", "other:p1",
                                              "nomystery-tc1:prob02"]
    assert tasks[0][1:] == (nomystery / "domain.pddl", nomystery / "prob01.pddl")
    for bad in ("transport-tc1", "other:p2", "nowhere"):
        with pytest.raises(ValueError):
            peer.suite_tasks([bad], tmp_path)


def test_markdown_table():
    rows = [{"task": "nomystery-tc1:prob25", "status": "complete", "seconds": 1.234, "peak_mb": 80.4,
             "frontier": peer.parse_frontier(SAMPLE)},
            {"task": "transport-tc4:p09", "status": "timeout", "seconds": 302.0, "peak_mb": 900.0,
             "frontier": None}]
    lines = peer.markdown_table(rows).splitlines()
    assert len(lines) == 4
    assert lines[2] == "| nomystery-tc1:prob25 | complete | 1.2 | 80 | 3 | 0:4 1:5 2:- |"
    assert lines[3] == "| transport-tc4:p09 | timeout | 302.0 | 900 |  |  |"


def fake_peer(tmp_path: Path, body: str) -> Path:
    """A stand-in for the peer's fast-downward.py: `body` runs with argv as the peer would get it."""
    script = tmp_path / "fake-peer" / "fast-downward.py"
    script.parent.mkdir(exist_ok=True)
    script.write_text("import os, subprocess, sys, time\n" + textwrap.dedent(body))
    return script


def run_fake(tmp_path: Path, body: str, **limits) -> peer.PeerRun:
    domain, problem = tmp_path / "domain.pddl", tmp_path / "prob01.pddl"
    domain.write_text("(define (domain d))")
    problem.write_text("(define (problem p))")
    return peer.run_peer(domain, problem, peer=fake_peer(tmp_path, body), search="fake()", **limits)


def test_run_peer_reads_the_frontier_from_a_fresh_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = run_fake(tmp_path, f"""
        assert sys.argv[1:4] == ["--build", "release", {str(tmp_path / 'domain.pddl')!r}], sys.argv
        assert sys.argv[5:] == ["--search", "fake()"], sys.argv
        assert os.listdir(".") == ["peer.log"], os.listdir(".")
        open("pareto_frontier.json", "w").write({SAMPLE!r})
    """)
    assert (run.status, run.returncode) == ("complete", 0), run.message
    assert run.frontier == peer.parse_frontier(SAMPLE)
    assert not (tmp_path / "pareto_frontier.json").exists()


def test_run_peer_reports_errors(tmp_path):
    run = run_fake(tmp_path, "print('translator crashed'); sys.exit(3)\n")
    assert (run.status, run.returncode, run.frontier) == ("error", 3, None)
    assert "translator crashed" in run.message


def test_run_peer_stops_at_the_time_limit(tmp_path):
    run = run_fake(tmp_path, """
        child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
        time.sleep(60)
    """, time_limit=1)
    assert run.status == "timeout"
    assert 1 <= run.seconds < 10


def test_run_peer_measures_the_whole_tree(tmp_path):
    """Parent and child hold 150 MB each at once: the peak is their sum, more than either alone."""
    hold = "block = bytearray(150 * 2**20); time.sleep(1.5)"
    run = run_fake(tmp_path, f"""
        child = subprocess.Popen([sys.executable, "-c", "import time; {hold}"])
        {hold}
        child.wait()
        open("pareto_frontier.json", "w").write('[{{"attacker cost": 4, "defender cost": 0}}]')
    """)
    assert run.status == "complete", run.message
    assert 300 <= run.peak_mb < 450


def test_run_peer_stops_at_the_memory_limit(tmp_path):
    """Two processes of 150 MB each pass a 250 MB limit together, though each stays under it."""
    hold = "block = bytearray(150 * 2**20); time.sleep(30)"
    run = run_fake(tmp_path, f"""
        child = subprocess.Popen([sys.executable, "-c", "import time; {hold}"])
        {hold}
    """, memory_mb=250)
    assert run.status == "memory", run.message
    assert run.seconds < 20


def test_run_peer_reports_a_failed_allocation_as_memory(tmp_path):
    run = run_fake(tmp_path, "block = bytearray(400 * 2**20)\n", memory_mb=200)
    assert run.status == "memory", run.message


def test_the_real_peer_on_the_smallest_tasks():
    """When the peer is built and the shared suites are here: the frontiers it gives on two small tasks."""
    root = peer.benchmarks_root()
    if not peer.peer_script().is_file() or root is None or not (root / peer.STACKELBERG_FOLDER).is_dir():
        pytest.skip("no Stackelberg peer build or no Stackelberg benchmarks on this machine")
    expected_frontiers = {"nomystery-tc1:prob25": [(0, 4), (1, 5)], "nomystery-tc2:prob25": [(0, 4), (1, 5), (2, None)]}
    for spec, expected in expected_frontiers.items():
        [(_, domain, problem)] = peer.suite_tasks([spec], root)
        run = peer.run_peer(domain, problem, time_limit=120)
        assert run.status == "complete", run.message
        assert [(p["budget"], p["optimum"]) for p in run.frontier] == expected
        assert run.peak_mb > 1


def test_cli_writes_json_and_resumes(tmp_path, monkeypatch, capsys):
    """The table on stdout, the JSON after every task; --resume runs only the tasks not yet recorded."""
    make_family(tmp_path, "aaai18-no-mystery-robustness-rs42-tc1", ["prob01.pddl", "prob02.pddl"])
    runs = tmp_path / "runs.txt"
    script = fake_peer(tmp_path, f"""
        open({str(runs)!r}, "a").write(os.path.basename(sys.argv[4]) + " " + sys.argv[6] + "\\n")
        open("pareto_frontier.json", "w").write('[{{"attacker cost": 7, "defender cost": 0}}]')
    """)
    search = tmp_path / "SEARCH"
    search.write_text("config_from_file()\n")
    monkeypatch.setenv("DOWNWARD_BENCHMARKS", str(tmp_path))
    monkeypatch.setenv("STACKELBERG_PEER", str(script))
    monkeypatch.setenv("STACKELBERG_SEARCH", str(search))
    results = tmp_path / "results.json"
    assert peer.main(["--suite", "nomystery-tc1:prob02", "--json", str(results)]) == 0
    assert "| nomystery-tc1:prob02 | complete |" in capsys.readouterr().out
    assert peer.main(["--suite", "nomystery-tc1", "--json", str(results), "--resume"]) == 0
    assert runs.read_text().splitlines() == ["prob02.pddl config_from_file()", "prob01.pddl config_from_file()"]
    saved = json.loads(results.read_text())
    assert saved["settings"]["search"] == "config_from_file()"
    assert [(t["task"], t["status"], t["frontier"]) for t in saved["tasks"]] == [
        ("nomystery-tc1:prob02", "complete", [{"budget": 0, "optimum": 7}]),
        ("nomystery-tc1:prob01", "complete", [{"budget": 0, "optimum": 7}])]


@pytest.mark.parametrize("sig", ["SIGTERM", "SIGINT"])
def test_stopping_the_cli_stops_the_peer(tmp_path, sig):
    """The peer runs in its own session, out of reach of a Ctrl-C or SIGTERM sent to the script: the script
    stops it, and removes its temporary directory."""
    import os
    import signal
    import subprocess
    import time

    make_family(tmp_path, "aaai18-no-mystery-robustness-rs42-tc1", ["prob01.pddl"])
    pid_file = tmp_path / "peer.pid"
    script = fake_peer(tmp_path, f"""
        open({str(pid_file)!r}, "w").write(f"{{os.getpid()}} {{os.getcwd()}}")
        time.sleep(60)
    """)
    environment = {**os.environ, "DOWNWARD_BENCHMARKS": str(tmp_path), "STACKELBERG_PEER": str(script)}
    # SIGINT as a terminal delivers it: a shell's background job (`.ci/run &`) ignores SIGINT, and its children
    # would inherit that
    cli = subprocess.Popen([sys.executable, str(REPO / "misc" / "benchmarks" / "stackelberg_peer.py"),
                            "--suite", "nomystery-tc1", "--search", "fake()"], env=environment,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 30
    while not (pid_file.exists() and " " in pid_file.read_text()) and time.monotonic() < deadline:
        time.sleep(0.05)
    pid, folder = pid_file.read_text().split(" ", 1)
    cli.send_signal(getattr(signal, sig))
    cli.communicate(timeout=30)
    time.sleep(0.2)
    try:
        os.kill(int(pid), signal.SIGKILL)  # a fake peer the script left running fails the test, and is stopped
        left_running = True
    except ProcessLookupError:
        left_running = False
    assert cli.returncode != 0
    assert not left_running
    assert not Path(folder).exists()
