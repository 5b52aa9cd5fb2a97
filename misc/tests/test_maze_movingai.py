import pytest

from maze_attack.grid import Grid, MazeError
from maze_attack.movingai import Scenario, format_map, format_scen, parse_map, read_map, read_scen


def test_map_roundtrip(tmp_path):
    g = Grid(4, 2, bytearray([0, 1, 0, 0, 0, 0, 1, 0]))
    p = tmp_path / "m.map"
    p.write_text(format_map(g))
    h = read_map(p)
    assert (h.width, h.height, h.walls) == (4, 2, g.walls)
    assert parse_map("type octile\nheight 1\nwidth 3\nmap\n.TG\n").walls == bytearray([0, 1, 0])


def test_scen_roundtrip(tmp_path):
    s = [Scenario(0, "m.map", 4, 2, (0, 0), (3, 1), 4.0)]
    p = tmp_path / "m.scen"
    p.write_text(format_scen(s))
    assert read_scen(p) == s


@pytest.mark.parametrize("text", ["type octile\nheight 2\nwidth 3\nmap\n...\n", "height x\nwidth 3\nmap\n...\n",
                                  "type octile\nheight 1\nwidth 3\nmap\n..?\n", "garbage line here\n",
                                  "type octile\nheight 1\nwidth 3\nmap\n....\n"])
def test_malformed_maps(text):
    with pytest.raises(MazeError):
        parse_map(text)


def test_malformed_scen(tmp_path):
    p = tmp_path / "bad.scen"
    p.write_text("version 1\n0\tm.map\t4\t2\t0\n")
    with pytest.raises(MazeError):
        read_scen(p)
