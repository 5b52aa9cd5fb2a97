"""The maze commands' progress bars (tqdm): driven to completion on a terminal, silent otherwise."""
import io
import sys

import pytest

from maze_attack import cli


class FakeTerminal(io.StringIO):
    """A stderr that says it is a terminal, so tqdm's disable=None shows the bar."""

    def isatty(self) -> bool:
        return True


EXPERIMENT = ["experiment", "--size", "7", "--mazes", "5", "--walls", "1", "--threats", "informed",
              "--references", "", "--jobs", "1", "--no-plots"]


@pytest.mark.parametrize("args, label", [
    (EXPERIMENT, "7x7"),
    (["build-table", "--mazes", "6", "--size", "7"], "t.json"),
    (["build-table", "--algorithm", "online", "--mazes", "4", "--validation", "0", "--size", "7"], "t.json"),
])
def test_the_bar_runs_to_completion_on_a_terminal(args, label, monkeypatch, tmp_path):
    terminal = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    mazes = args[args.index("--mazes") + 1]
    cli.main([*args, "--out", str(tmp_path / "t.json" if args[0] == "build-table" else tmp_path)])
    shown = terminal.getvalue()
    assert f"{label}: 100%" in shown and f"{mazes}/{mazes}" in shown
    assert f"{int(mazes) + 1}/{mazes}" not in shown  # one update per maze, no more


def test_nothing_is_drawn_when_stderr_is_not_a_terminal(tmp_path, capsys):
    cli.main([*EXPERIMENT, "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert err.startswith("# 7x7: 5 mazes in ") and err.count("\n") == 1  # the summary line only
    assert "\r" not in err and "%|" not in err
