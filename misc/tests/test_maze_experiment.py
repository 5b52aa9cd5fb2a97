import csv

from maze_attack.experiment import Config, run_experiment
from maze_attack.report import to_csv, write_outputs


def test_jobs_do_not_change_results():
    cfg = Config(size=11, mazes=40, seed=3)
    a, b = run_experiment(cfg, jobs=1), run_experiment(cfg, jobs=2)
    assert a.rows() == b.rows()


def test_rows_and_outputs(tmp_path):
    cfg = Config(size=11, mazes=30, attack="both", references=("random", "optimal", "no-table"))
    outcome = run_experiment(cfg)
    rows = outcome.rows()
    names = {r["threat"] for r in rows}
    assert {"informed", "agent-heuristic", "blackbox", "informed-paper", "random", "optimal", "no-table"} <= names
    for r in rows:
        if r["threat"] in ("informed", "optimal"):
            assert 0 <= r["success_rate"] <= 100
    opt = {r["walls"]: r["success_rate"] for r in rows if r["threat"] == "optimal"}
    inf = {r["walls"]: r["success_rate"] for r in rows if r["threat"] == "informed"}
    assert all(opt[k] >= inf[k] for k in (1, 2))
    files = write_outputs([outcome], tmp_path)
    assert (tmp_path / "results.csv").read_text() == to_csv(rows)
    assert any(p.suffix == ".png" for p in files)
    assert len(list(csv.DictReader(open(tmp_path / "results.csv")))) == len(rows)
