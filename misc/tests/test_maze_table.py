import json

import pytest

from maze_attack.grid import MazeError
from maze_attack.table import WindowTable, load_table, save_table, shipped_table
from maze_attack.windows import rotations, rows_to_ring


def test_roundtrip_and_matching(tmp_path):
    t = WindowTable({"#.#/.X./...": 5, "#A./.X./...": 2}, params={"x": 1}, anchored=True,
                    stats={"#A./.X./...": {"trials": 3, "successes": 2}})
    path = tmp_path / "sub" / "t.json"
    save_table(t, path)
    u = load_table(path)
    assert u.counts == t.counts and u.params == t.params and u.anchored and u.stats == t.stats
    for r in rotations(rows_to_ring("#.#/.X./...")):
        assert u.matches(r)
    assert not u.matches(rows_to_ring(".../.X./..."))
    assert [p.name for p in path.parent.iterdir()] == ["t.json"]  # no temp file left behind


@pytest.mark.parametrize("content", ["{", json.dumps({"format": "x"}),
                                     json.dumps({"format": "maze-attack-window-table", "version": 99}),
                                     json.dumps({"format": "maze-attack-window-table", "version": 1,
                                                 "windows": [{"window": "bad"}]})])
def test_bad_tables(tmp_path, content):
    p = tmp_path / "t.json"
    p.write_text(content)
    with pytest.raises(MazeError):
        load_table(p)


def test_shipped_tables_load():
    for name in ("euclidean-t0-k231", "manhattan-t10-k45", "online-informed", "online-agent-heuristic",
                 "online-blackbox"):
        assert len(shipped_table(name)) > 0
    with pytest.raises(MazeError):
        shipped_table("nope")
