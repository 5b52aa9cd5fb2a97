"""misc/benchmarks/stackelberg_frontier.py: the round-robin task order, and --concurrent, which runs ours and
the peer at once, each on a core of its own (fake stand-ins for both, which record where and when they ran)."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest

from conftest import REPO
from test_stackelberg_peer import fake_peer, make_family

sys.path.insert(0, str(REPO / "misc" / "benchmarks"))
import stackelberg_frontier as frontier  # noqa: E402

# Records the process's cores and its start and end on the system-wide monotonic clock, then sleeps a second.
RECORD = """
start = time.monotonic()
time.sleep(1)
open({log!r}, "a").write(json.dumps([{who!r}, sorted(os.sched_getaffinity(0)), start, time.monotonic()]) + "\\n")
"""


def test_interleaved_takes_families_round_robin():
    tasks = [(f"{family}:{problem}", Path(), Path()) for family, problems in
             (("a", ["p1", "p2", "p3"]), ("b", ["q1"]), ("c", ["r1", "r2"])) for problem in problems]
    assert [name for name, _, _ in frontier.interleaved(tasks)] == ["a:p1", "b:q1", "c:r1", "a:p2", "c:r2", "a:p3"]


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="--concurrent needs 2 cores")
def test_concurrent_runs_both_at_once_on_cores_of_their_own(tmp_path, monkeypatch, capsys):
    make_family(tmp_path, "aaai18-no-mystery-robustness-rs42-tc1", ["prob01.pddl"])
    log = tmp_path / "runs.log"
    peer = fake_peer(tmp_path, "import json\n" + RECORD.format(log=str(log), who="peer") +
                     "open('pareto_frontier.json', 'w').write('[{\"attacker cost\": 5, \"defender cost\": 0}]')\n")
    ours = tmp_path / "ours" / "robustness-curve.py"  # our command's stand-in: the frontier.json it writes
    ours.parent.mkdir()
    ours.write_text("import json, os, sys, time\n" + RECORD.format(log=str(log), who="ours") +
                    "out = sys.argv[sys.argv.index('--out') + 1]; os.makedirs(out)\n"
                    "open(os.path.join(out, 'frontier.json'), 'w').write(json.dumps("
                    "{'complete': True, 'frontier': [{'budget': 0, 'optimum': 5, 'removed': []}]}))\n")
    monkeypatch.setattr(frontier, "REPO", ours.parent)
    monkeypatch.setenv("DOWNWARD_BENCHMARKS", str(tmp_path))
    monkeypatch.setenv("STACKELBERG_PEER", str(peer))
    search = tmp_path / "SEARCH"
    search.write_text("fake()\n")
    monkeypatch.setenv("STACKELBERG_SEARCH", str(search))
    results = tmp_path / "results.json"
    assert frontier.main(["--suite", "nomystery-tc1", "--concurrent", "--json", str(results)]) == 0
    runs = {who: (cores, start, end) for who, cores, start, end in map(json.loads, log.read_text().splitlines())}
    (ours_cores, ours_start, ours_end), (peer_cores, peer_start, peer_end) = runs["ours"], runs["peer"]
    assert len(ours_cores) == len(peer_cores) == 1 and ours_cores != peer_cores
    assert ours_start < peer_end and peer_start < ours_end  # they overlapped in time
    saved = json.loads(results.read_text())
    assert saved["settings"]["concurrent"] == {"ours_core": ours_cores[0], "peer_core": peer_cores[0]}
    [row] = saved["tasks"]
    assert (row["ours"]["status"], row["peer"]["status"], row["same_frontier"]) == ("complete", "complete", True)
    assert "| nomystery-tc1:prob01 | complete |" in capsys.readouterr().out


def test_concurrent_needs_the_peer(tmp_path, monkeypatch):
    make_family(tmp_path, "aaai18-no-mystery-robustness-rs42-tc1", ["prob01.pddl"])
    monkeypatch.setenv("DOWNWARD_BENCHMARKS", str(tmp_path))
    with pytest.raises(SystemExit) as stopped:
        frontier.main(["--suite", "nomystery-tc1", "--concurrent", "--no-peer"])
    assert stopped.value.code == 2
