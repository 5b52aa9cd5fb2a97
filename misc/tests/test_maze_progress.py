from maze_attack.progress import Progress


def test_progress_writes_only_when_enabled(capsys):
    p = Progress(3, "x", enabled=False)
    p(3)
    p.close()
    assert capsys.readouterr().err == ""
    q = Progress(2, "x", enabled=True)
    q(2)
    q.close()
    assert "2/2" in capsys.readouterr().err
