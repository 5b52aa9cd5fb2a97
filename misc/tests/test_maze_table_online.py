from maze_attack.table_online import build_online_table


def test_online_table_small():
    t = build_online_table(40, 11, 0.25, "euclidean", "informed", seed=2, validation=20)
    assert t.anchored and t.params["cutoff"] > 0 and len(t) > 0
    for w, s in t.stats.items():
        assert s["successes"] >= t.params["cutoff"] * s["trials"] and s["trials"] >= 3
