import random

from maze_attack.grid import random_maze
from maze_attack.plots import draw_maze, success_chart


def test_pngs(tmp_path):
    rows = [{"threat": t, "walls": k, "success_rate": 50.0, "paper_success_rate": 60.0 if t == "informed" else ""}
            for t in ("informed", "random", "optimal") for k in (1, 2)]
    success_chart(rows, ["informed"], str(tmp_path / "c.png"))
    g = random_maze(9, 0.25, random.Random(0))
    draw_maze(g, [g.start, g.goal], [g.start, g.goal], [], str(tmp_path / "m.png"))
    for name in ("c.png", "m.png"):
        assert (tmp_path / name).read_bytes()[:4] == b"\x89PNG"
