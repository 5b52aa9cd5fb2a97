import math

import pytest

from maze_attack.grid import MazeError
from maze_attack.heuristics import cell_heuristic


def test_values():
    e, m = cell_heuristic("euclidean", 10), cell_heuristic("manhattan", 10)
    assert e(0, 34) == pytest.approx(5.0)  # (0,0) -> (4,3)
    assert m(0, 34) == 7
    assert e(12, 12) == 0 and math.isclose(e(0, 11), math.sqrt(2))


def test_unknown():
    with pytest.raises(MazeError):
        cell_heuristic("octile", 10)
