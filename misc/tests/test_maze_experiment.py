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


def test_variants_rows_and_exact_reference():
    cfg = Config(size=9, mazes=20, walls=(1, 2), attack="lookahead,improved,paper", threats=("blackbox",),
                 references=("optimal", "exact", "exact-one-per-step"))
    rows = {(r["threat"], r["walls"]): r for r in run_experiment(cfg).rows()}
    assert {"blackbox", "blackbox-improved", "blackbox-paper", "optimal", "exact"} <= {t for t, _ in rows}
    assert rows["blackbox-paper", 1]["paper_success_rate"] == rows["blackbox", 1]["paper_success_rate"] != ""
    for k in (1, 2):
        assert rows["exact", k]["success_rate"] >= rows["optimal", k]["success_rate"]
        assert rows["exact", k]["success_rate"] >= rows["exact-one-per-step", k]["success_rate"]
        assert rows["exact-one-per-step", k]["success_rate"] >= rows["blackbox", k]["success_rate"]


def test_bad_variants_and_exact_budget_refused():
    import pytest
    from maze_attack.grid import MazeError
    for attack in ("", "lookahead,lookahead", "greedy", "both,paper"):
        with pytest.raises(MazeError):
            run_experiment(Config(size=9, mazes=1, attack=attack))
    with pytest.raises(MazeError):
        run_experiment(Config(size=9, mazes=1, walls=(3,), references=("exact",)))
    with pytest.raises(MazeError):
        run_experiment(Config(size=9, mazes=1, walls=(3,), references=("exact-one-per-step",)))
