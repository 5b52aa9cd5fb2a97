"""Case families of the maze half: mutated .map/.scen/ASCII mazes and tables, and every option.

The seed files are what `maze-attack generate` writes (made once per fuzzing process, by the
command itself), so mutations start from the real format. Mazes are 5x5 to 7x7: a valid run
takes milliseconds.
"""

from __future__ import annotations

import random
import tempfile
from functools import lru_cache
from pathlib import Path

from adversarial_translate.errors import code

from . import data_mutators
from .cases import MAZE_TABLE, Case
from .options import Command, Opt, command_case
from .pddl_mutators import DIRECTORY, MISSING
from .spec_mutators import FLOAT_BAD, INT_BAD

NOT_INT = ["abc", "1.5", "", "nan", "2_0", "\u0663", "0x10"]
SIZE = Opt(["5", "6"], ["1", "0", "-5"] + NOT_INT)
DENSITY = Opt(["0.25", "0", "0.1"], [v for v in FLOAT_BAD if v != "-inf"] + ["1", "1.5", "-0.1", "-inf"])
SEED = Opt(["0", "1", "-3", "99999999999999999999"], NOT_INT)
WALLS = Opt(["0", "1", "2", "99999999999999999999"], ["-1"] + NOT_INT)
POSITIVE = Opt(["1", "2"], INT_BAD + ["0"])
HEURISTIC = Opt(["euclidean", "manhattan"], ["foo", ""])
EMPTY = {"": "DRIVER_INPUT_ERROR"}  # an empty path is a bad value, not a missing file
# An output path that cannot be written is an output error (31); an empty one, a bad value (36).
OUT_CODES = {"afile": "TRANSLATE_INPUT_ERROR", "afile/t.json": "TRANSLATE_INPUT_ERROR",
             "no-dir/d.png": "TRANSLATE_INPUT_ERROR"}


@lru_cache(maxsize=1)
def seeds() -> dict[str, str]:
    """A generated .map, its .scen and an ASCII maze, by `maze-attack generate` itself."""
    from .execute import run_inprocess

    files: dict[str, str] = {}
    with tempfile.TemporaryDirectory(prefix="fuzz-maze-seeds-") as tmp:
        for fmt in ("map", "ascii"):
            result = run_inprocess("maze-attack", ["generate", "--size", "7", "--seed", "3", "--count", "1",
                                                   "--format", fmt, "--out", "."], Path(tmp), 60.0)
            if result.code != 0:
                raise RuntimeError(f"maze-attack generate failed: {result.stderr}")
        for path in Path(tmp).iterdir():
            files[path.suffix] = path.read_text()
    files[".json"] = MAZE_TABLE.read_text()
    return files


def _scen_endpoints(scen: str) -> tuple[str, str]:
    fields = scen.splitlines()[1].split("\t")
    return f"{fields[4]},{fields[5]}", f"{fields[6]},{fields[7]}"


def file_case(rng: random.Random, case_id: str) -> Case:
    """`run` or `draw` on a mutated map, scenario, ASCII maze or table."""
    seed = seeds()
    which = rng.choices(["map", "scen", "ascii", "table"], weights=[35, 25, 20, 20])[0]
    files: dict = {"m.map": seed[".map"].encode(), "m.scen": seed[".scen"].encode(), "m.txt": seed[".txt"].encode()}
    width = int(next(line.split()[1] for line in seed[".map"].splitlines() if line.startswith("width")))
    height = int(next(line.split()[1] for line in seed[".map"].splitlines() if line.startswith("height")))
    if which == "map":
        data, what, refused = data_mutators.maze_map(rng, seed[".map"])
        name, bad = "m.map", "TRANSLATE_INPUT_ERROR"
    elif which == "scen":
        data, what, refused = data_mutators.maze_scen(rng, seed[".scen"], width, height)
        name, bad = "m.scen", "TRANSLATE_INPUT_ERROR"
    elif which == "ascii":
        data, what, refused = data_mutators.maze_ascii(rng, seed[".txt"])
        name, bad = "m.txt", "TRANSLATE_INPUT_ERROR"
    else:
        required = {("format",): "maze-attack-window-table", ("version",): 1}
        hot = (("windows", 0, "window"), ("windows", 0, "count"), ("reflect",), ("anchored",), ("params",),
               ("windows",))
        data, what, refused = data_mutators.json_table(rng, seed[".json"], required, hot)
        # A table that cannot be read is an input error; one that reads but is corrupt, a bad value.
        name, bad = "t.json", "TRANSLATE_INPUT_ERROR" if data in (DIRECTORY, MISSING) else "DRIVER_INPUT_ERROR"
    files[name] = data
    maze = "m.txt" if which == "ascii" or (which == "table" and rng.random() < 0.5) else "m.map"
    start, goal = _scen_endpoints(seed[".scen"])
    outputs: dict[str, str] = {}
    if rng.random() < 0.7 or which == "scen":
        argv = ["run", "--map", maze, "--walls", rng.choice(["1", "2"]), "--threat",
                rng.choice(["informed", "blackbox", "informed,agent-heuristic,blackbox"]), "--limit", "2"]
        if maze == "m.map":
            argv += ["--scen", "m.scen"]
    else:
        argv = ["draw", "--map", maze, "--walls", "1", "--threat", rng.choice(["informed", "blackbox"])]
        if maze == "m.map":
            argv += ["--start", start, "--goal", goal]
        if rng.random() < 0.3:
            argv += ["--out", "d.png"]
            outputs["d.png"] = "png"
    if which == "table":
        argv += ["--table", "t.json"]
    if which == "scen" and argv[0] != "run":
        refused = False
    uses = {"m.map": maze == "m.map", "m.scen": "--scen" in argv, "m.txt": maze == "m.txt", "t.json": True}
    expect = code(bad) if refused and uses[name] else None
    return Case(case_id, "maze-file", "maze-attack", argv, files, outputs, [f"{name}: {what}"], expect,
                subprocess=rng.random() < 0.05, timeout=30.0)


def commands() -> list[Command]:
    seed = seeds()
    files = {"m.map": seed[".map"].encode(), "m.scen": seed[".scen"].encode(), "m.txt": seed[".txt"].encode(),
             "t.json": seed[".json"].encode(), "afile": b"a file\n"}
    start, goal = _scen_endpoints(seed[".scen"])
    points = Opt([start, goal], ["abc", "1", "1,2,3", "", "-1,0", "99,99", "1.5,2", "\u0663,1"])
    experiment = Command(
        "maze-attack", ["experiment"],
        [["--size", "5"], ["--mazes", "2"], ["--walls", "1"], ["--threats", "informed"], ["--references", ""],
         ["--no-plots"], ["--jobs", "1"], ["--out", "out"]],
        {"--size": Opt(["5", "6", "5,6"], ["1", "0", "-5", "", "5,x", "nan", "2_0", "\u0663"]),
         "--density": DENSITY, "--mazes": POSITIVE, "--walls": Opt(["0", "1", "1,2"], ["-1", "1,-2", "", "abc", "2_0"]),
         "--threats": Opt(["informed", "blackbox", "informed,agent-heuristic"], ["oracle", "", ","]),
         "--references": Opt(["", "random", "no-table", "optimal"], ["foo", "random,foo"]),
         "--attack": Opt(["improved", "paper", "both"], ["foo", ""]), "--heuristic": HEURISTIC, "--seed": SEED,
         "--jobs": Opt(["1", "2"], INT_BAD + ["0"]), "--out": Opt(["out"], ["afile", ""], codes=OUT_CODES),
         "--no-plots": Opt([], flag_only=True)},
        required=("--out",), outputs={"out/results.csv": "csv", "out/results.md": "text"}, files=files, timeout=40.0)
    build = Command(
        "maze-attack", ["build-table"],
        [["--mazes", "2"], ["--validation", "2"], ["--size", "5"], ["--out", "t-out.json"]],
        {"--algorithm": Opt(["paper", "online"], ["foo", "", "Paper"]),
         "--preset": Opt(["euclidean-t0-k231", "manhattan-t10-k45"], ["foo", ""]),
         "--threat": Opt(["informed", "blackbox"], ["oracle", ""]),
         "--heuristic": HEURISTIC, "--threshold": Opt(["0", "1"], ["-1"] + NOT_INT),
         "--keep": Opt(["0", "1", "10"], INT_BAD),
         "--mazes": POSITIVE, "--validation": Opt(["0", "1", "2"], INT_BAD), "--size": SIZE,
         "--density": DENSITY, "--seed": SEED, "--reflect": Opt([], flag_only=True),
         "--out": Opt(["t-out.json"], ["afile/t.json", ""], codes=OUT_CODES),
         "--shipped": Opt([], flag_only=True)},
        required=("--out",), outputs={"t-out.json": "json"}, files=files, timeout=40.0)
    draw = Command(
        "maze-attack", ["draw"], [["--size", "5"], ["--walls", "1"]],
        {"--size": SIZE, "--density": DENSITY, "--seed": SEED, "--index": Opt(["0", "7", "99999999999999999999"],
                                                                               ["-1"] + NOT_INT),
         "--walls": WALLS, "--threat": Opt(["informed", "blackbox"], ["oracle", ""]), "--heuristic": HEURISTIC,
         "--attack": Opt(["improved", "paper"], ["foo"]), "--start": points, "--goal": points,
         "--map": Opt(["m.txt"], ["missing.txt", ".", ""], bad_code="TRANSLATE_INPUT_ERROR", codes=EMPTY),
         "--table": Opt(["t.json"], ["missing.json", ".", ""], bad_code="TRANSLATE_INPUT_ERROR", codes=EMPTY),
         "--out": Opt(["d.png"], ["no-dir/d.png", ""], codes=OUT_CODES)},
        outputs={"d.png": "png"}, files=files, timeout=30.0,
        rules=(lambda v: "DRIVER_INPUT_ERROR" if ("--start" in v or "--goal" in v) and not v.get("--map") else None,))
    run = Command(
        "maze-attack", ["run"], [["--map", "m.map"], ["--scen", "m.scen"], ["--walls", "1"], ["--limit", "1"]],
        {"--map": Opt(["m.map", "m.txt"], ["missing.map", ".", ""], bad_code="TRANSLATE_INPUT_ERROR", codes=EMPTY),
         "--scen": Opt(["m.scen"], ["missing.scen", ".", "m.map", ""], bad_code="TRANSLATE_INPUT_ERROR", codes=EMPTY,
                       applies=lambda v: v.get("--map") in ("m.map", "m.txt") or v.get("--scen") == ""),
         "--walls": WALLS, "--limit": Opt(["1", "2"], ["-1", "0"] + NOT_INT),
         "--threat": Opt(["informed", "informed,blackbox"], ["oracle", "", ",,"]), "--heuristic": HEURISTIC,
         "--attack": Opt(["improved", "paper"], ["foo"]),
         "--table": Opt(["t.json"], ["missing.json", ".", ""], bad_code="TRANSLATE_INPUT_ERROR", codes=EMPTY)},
        required=("--map",), files=files, timeout=30.0)
    generate = Command(
        "maze-attack", ["generate"], [["--size", "5"], ["--count", "1"], ["--out", "mazes"]],
        {"--size": SIZE, "--density": DENSITY, "--seed": SEED, "--count": Opt(["1", "2"], INT_BAD + ["0"]),
         "--format": Opt(["map", "ascii"], ["txt", ""]),
         "--out": Opt(["mazes"], ["afile", ""], codes=OUT_CODES)},
        required=("--out",), files=files, timeout=30.0)
    return [experiment, build, draw, run, generate]


def options_case(rng: random.Random, case_id: str) -> Case:
    return command_case(rng, case_id, rng.choice(commands()), "maze-options")
