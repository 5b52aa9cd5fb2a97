"""misc/benchmarks/one_core_race.py: planner=auto and a candidate alone, each on one core, on a real
Stackelberg task; the summary's fastest candidate and auto's ratio to it."""

from __future__ import annotations

import json
import sys

import pytest

from conftest import REPO, benchmarks_root

sys.path.insert(0, str(REPO / "misc" / "benchmarks"))
import one_core_race  # noqa: E402


def _run(seconds: float, status: str = "complete", planner: str | None = None) -> dict:
    return {"status": status, "seconds": seconds, "frontier": [{"budget": 0, "optimum": 5.0}], "planner": planner}


def test_the_race_is_measured_against_the_fastest_candidate_alone():
    runs = {"auto": _run(3.0, planner="astar(ipdb())"), "astar(lmcut())": _run(12.0),
            "astar(ipdb())": _run(1.5), "symbolic()": _run(0.5, status="out-of-memory")}
    assert one_core_race.fastest_alone(runs) == ("astar(ipdb())", 1.5)
    assert one_core_race.cost_of_racing(runs) == 2.0
    assert not one_core_race.disagreeing(runs)
    runs["astar(lmcut())"]["frontier"] = [{"budget": 0, "optimum": 6.0}]
    assert one_core_race.disagreeing(runs)
    table = one_core_race.markdown([{"task": "t", "runs": runs}], list(runs))
    assert "| t | 3.00 (astar(ipdb())) | 12.00 | 1.50 | out-of-memory | astar(ipdb()) | 2.00 |" in table
    assert "fastest alone: astar(ipdb()) 1" in table and "disagree: 1 t" in table


@pytest.mark.skipif(benchmarks_root() is None or not (benchmarks_root() / "stackelberg-aaai18").is_dir(),
                    reason="the shared Stackelberg benchmarks are not here")
def test_a_real_task_on_one_core(tmp_path, capsys):
    out = tmp_path / "race.json"
    assert one_core_race.main(["--suite", "nomystery-tc1:prob01", "--planners", "auto", "astar(blind())",
                               "--time-limit", "60", "--json", str(out)]) == 0
    row, = json.loads(out.read_text())["tasks"]
    assert set(row["runs"]) == {"auto", "astar(blind())"}
    assert all(run["status"] == "complete" for run in row["runs"].values())
    assert row["runs"]["auto"]["planner"] in ("astar(lmcut())", "astar(ipdb())", "symbolic()", "astar(blind())")
    assert "tasks whose complete frontiers disagree: 0" in capsys.readouterr().out
