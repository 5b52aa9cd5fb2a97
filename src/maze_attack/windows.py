"""3x3 windows around a cell and their canonical form up to rotation (reflection optional).

A window is the ring of the 8 cells around a centre, clockwise from the top-left, each FREE (0),
WALL (1) or OFF-map (2). Rotating the grid by 90 degrees shifts the ring by two, so rotation
classes are cheap to enumerate. Tables store the human-readable row form, e.g. ``"#.#/.X./~~~"``.
"""
from __future__ import annotations

OFF = 2
AGENT = 3  # only in anchored windows: the agent's own cell, which fixes the rotation
RING_OFFSETS: tuple[tuple[int, int], ...] = ((-1, -1), (0, -1), (1, -1), (1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0))
SYMBOLS = ".#~A"
# Row-major 3x3 position of each ring index (centre is position 4).
_RING_TO_ROWMAJOR = (0, 1, 2, 5, 8, 7, 6, 3)

Ring = tuple[int, ...]


def ring_at(walls: bytearray, width: int, height: int, cell: int) -> Ring:
    """The 8 cells around ``cell`` (walls and off-map borders included)."""
    x, y = cell % width, cell // width
    out = []
    for dx, dy in RING_OFFSETS:
        nx, ny = x + dx, y + dy
        out.append(walls[ny * width + nx] if 0 <= nx < width and 0 <= ny < height else OFF)
    return tuple(out)


# Ring index of the agent when it stands north/east/south/west of the centre.
_AGENT_SLOT = {(0, -1): 1, (1, 0): 3, (0, 1): 5, (-1, 0): 7}


def anchored_ring_at(walls: bytearray, width: int, height: int, cell: int, agent: int) -> Ring:
    """Like ring_at, with the agent's cell marked AGENT when it is a 4-neighbour of ``cell``."""
    ring = list(ring_at(walls, width, height, cell))
    slot = _AGENT_SLOT.get((agent % width - cell % width, agent // width - cell // width))
    if slot is not None:
        ring[slot] = AGENT
    return tuple(ring)


def rotations(ring: Ring, reflect: bool = False) -> list[Ring]:
    """All images of ``ring`` under 90-degree rotations (and mirror images if ``reflect``)."""
    images = [ring[2 * r:] + ring[:2 * r] for r in range(4)]
    if reflect:
        mirror = tuple(ring[(2 - i) % 8] for i in range(8))  # swap left and right columns
        images += [mirror[2 * r:] + mirror[:2 * r] for r in range(4)]
    return images


def ring_to_rows(ring: Ring) -> str:
    cells = ["X"] * 9
    for i, v in enumerate(ring):
        cells[_RING_TO_ROWMAJOR[i]] = SYMBOLS[v]
    s = "".join(cells)
    return f"{s[0:3]}/{s[3:6]}/{s[6:9]}"


def rows_to_ring(rows: str) -> Ring:
    """Parse ``"#.#/.X./~~~"``; raises ValueError on anything else."""
    flat = rows.replace("/", "")
    if len(flat) != 9 or rows.count("/") != 2 or flat[4] != "X":
        raise ValueError(f"bad window {rows!r}")
    try:
        return tuple(SYMBOLS.index(flat[_RING_TO_ROWMAJOR[i]]) for i in range(8))
    except ValueError:
        raise ValueError(f"bad window {rows!r}") from None


def canonical(ring: Ring, reflect: bool = False) -> str:
    """Representative of the equivalence class: the smallest row string over all images."""
    return min(ring_to_rows(r) for r in rotations(ring, reflect))


def ring_code(ring: Ring) -> int:
    """Base-4 integer of a ring, for fast set membership during the attack."""
    code = 0
    for v in ring:
        code = code * 4 + v
    return code
