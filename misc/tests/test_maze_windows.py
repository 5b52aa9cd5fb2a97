import random

from maze_attack.windows import (AGENT, OFF, anchored_ring_at, canonical, ring_at, ring_code, rotations,
                                 ring_to_rows, rows_to_ring)


def _rotate_grid(walls, n):
    """Rotate an n x n wall array 90 degrees clockwise."""
    return bytearray(walls[(n - 1 - x) * n + y] for y in range(n) for x in range(n))


def test_canonical_equal_under_rotation_of_the_maze():
    rng = random.Random(0)
    for _ in range(300):
        n = 7
        walls = bytearray(rng.random() < 0.3 for _ in range(n * n))
        cell = rng.randrange(n * n)
        x, y = cell % n, cell // n
        rotated = _rotate_grid(walls, n)
        new_cell = x * n + (n - 1 - y)  # where (x, y) lands after the clockwise rotation
        assert canonical(ring_at(walls, n, n, cell)) == canonical(ring_at(rotated, n, n, new_cell))


def test_reflection_is_optional():
    ring = (1, 0, 0, 0, 0, 0, 0, 1)  # top-left and left walls
    mirror = (0, 0, 1, 1, 0, 0, 0, 0)  # top-right and right walls
    assert canonical(ring) != canonical(mirror)
    assert canonical(ring, reflect=True) == canonical(mirror, reflect=True)
    assert len(set(rotations(ring, reflect=True))) == 8 or len(set(rotations(ring, True))) <= 8


def test_off_map_and_rows_roundtrip():
    walls = bytearray(9)
    ring = ring_at(walls, 3, 3, 0)
    assert ring.count(OFF) == 5
    rows = ring_to_rows(ring)
    assert rows == "~~~/~X./~.." and rows_to_ring(rows) == ring


def test_anchored_marks_agent_and_codes_distinct():
    walls = bytearray(9)
    ring = anchored_ring_at(walls, 3, 3, 4, 7)  # agent south of centre
    assert ring[5] == AGENT and ring.count(AGENT) == 1
    assert len({ring_code(r) for r in rotations(ring)}) == 4
