import pytest

from maze_attack.dstar_lite import DStarLite
from maze_attack.grid import Grid, MazeError
from maze_attack.threats import THREATS, parse_threats


def test_predictions_on_open_grid():
    g = Grid(5, 5, bytearray(25), 12, 24)  # centre -> bottom-right corner
    agent = DStarLite(g)
    informed = THREATS["informed"].predictor("euclidean", 5)(agent)
    ah = THREATS["agent-heuristic"].predictor("euclidean", 5)(agent)
    bb = THREATS["blackbox"].predictor("euclidean", 5)(agent)
    assert informed == agent.next_cell()
    assert ah in (13, 17) and bb == 13  # Manhattan tie east/south -> first in N/E/S/W order


def test_parse_threats():
    assert parse_threats("informed, blackbox") == ["informed", "blackbox"]
    with pytest.raises(MazeError, match="unknown threat"):
        parse_threats("informed,oracle")
