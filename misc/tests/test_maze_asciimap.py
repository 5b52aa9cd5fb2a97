import pytest

from maze_attack.asciimap import format_ascii, load_maze, parse_ascii
from maze_attack.grid import MazeError
from maze_attack.movingai import format_map


def test_roundtrip_and_autodetect(tmp_path):
    text = "S.#\n..G\n"
    g = parse_ascii(text)
    assert (g.width, g.height, g.start, g.goal) == (3, 2, 0, 5) and format_ascii(g) == text
    (tmp_path / "a.txt").write_text(text)
    (tmp_path / "a.map").write_text(format_map(g))
    assert load_maze(tmp_path / "a.txt").walls == load_maze(tmp_path / "a.map").walls


@pytest.mark.parametrize("text", ["", "S.\n...\n", "S?G\n", "SSG\n"])
def test_malformed(text):
    with pytest.raises(MazeError):
        parse_ascii(text)
