"""Command line: ``maze-attack {experiment,build-table,draw,run,generate}``.

Every user error becomes one line on stderr and FD's matching exit code (the shared
adversarial_translate.errors module), never a traceback: a bad option value is the driver's input
error (36, MazeError), a map, scenario or table file that cannot be read or a map or scenario that
cannot be used the translator's input error (31, MazeFileError, as for PDDL), and an output that
cannot be written 31 too. A table that reads but is not a table is a bad value (36), as in the
planner's `table=`.
"""
from __future__ import annotations

import argparse
import math
import random
import re
import sys
import time
from pathlib import Path
from typing import Callable

from tqdm import tqdm

from adversarial_translate.resources import available_cores
from adversarial_translate.errors import INTERRUPTED, OutputError, TranslateError, UsageError, exit_on

from .asciimap import format_ascii, load_maze
from .attack import run_online_attack
from .dstar_lite import DStarLite
from .grid import Grid, MazeError, MazeFileError, random_maze
from .lookahead import run_lookahead_attack
from .heuristics import NAMES as HEURISTICS
from .movingai import Scenario, format_map, format_scen, read_scen
from .table import WindowTable, load_table, save_table, shipped_table
from .threats import THREATS, parse_threats

PROG = "maze-attack"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line instead of usage + message
        raise MazeError(message)


# Numbers as people type them: ASCII digits only, so `2_0` and digits of other scripts (which int()
# and float() accept) are refused like any other typo, and floats must be finite.
_INT = re.compile(r"[+-]?[0-9]+\Z")
_FLOAT = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?\Z")


def _int(text: str, what: str, minimum: int | None = None) -> int:
    if not _INT.match(text):
        raise MazeError(f"{what} must be an integer, got {text!r}")
    value = int(text)
    if minimum is not None and value < minimum:
        raise MazeError(f"{what} must be >= {minimum}, got {value}")
    return value


def _ints(text: str, what: str, minimum: int = 0) -> tuple[int, ...]:
    values = tuple(_int(v.strip(), what, minimum) for v in text.split(",") if v.strip())
    if not values:
        raise MazeError(f"{what} must be comma-separated integers >= {minimum}, got {text!r}")
    return values


def _integer(minimum: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer >= minimum (argparse names the option in its message)."""
    def parse(text: str) -> int:
        try:
            return _int(text, "the value", minimum)
        except MazeError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    return parse


def _fraction(text: str) -> float:
    """An argparse type: a wall density in [0, 1)."""
    if not _FLOAT.match(text) or not (math.isfinite(float(text)) and 0 <= float(text) < 1):
        raise argparse.ArgumentTypeError(f"must be a number in [0, 1), got {text!r}")
    return float(text)


def _text(text: str) -> str:
    """An argparse type: a non-empty value (an empty --out would mean the current directory, an
    empty --map or --scen would be taken for no file at all)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("must not be empty")
    return text


def _threat(text: str) -> str:
    """An argparse type: exactly one threat model."""
    if text not in THREATS:
        raise argparse.ArgumentTypeError(f"unknown threat model {text!r} (choose from {', '.join(THREATS)})")
    return text


def _threat_list(text: str) -> str:
    try:
        parse_threats(text)
    except MazeError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _xy(text: str | None, what: str) -> tuple[int, int] | None:
    if text is None:
        return None
    parts = text.split(",")
    if len(parts) != 2 or not all(_INT.match(v.strip()) for v in parts):
        raise MazeError(f"{what} must be x,y, got {text!r}")
    return int(parts[0]), int(parts[1])


def _bar(total: int, label: str) -> tqdm:
    """A progress bar on stderr, shown only when stderr is a terminal (tqdm's disable=None)."""
    return tqdm(total=total, desc=label, unit="maze", disable=None)


def _table_for(threat: str, mode: str, path: str | None) -> WindowTable | None:
    """The table of the attack; None for lookahead, which simulates the agent instead (a --table
    is still read, so a bad file fails as for the other variants)."""
    table = load_table(path) if path else None
    if mode == "lookahead":
        return None
    if table is not None:
        return table
    t = THREATS[threat]
    return shipped_table(t.online_table if mode == "improved" else t.table)


def _experiment(a: argparse.Namespace) -> None:
    from .experiment import REFERENCES, Config, parse_attacks, run_experiment
    from .report import to_markdown, write_outputs
    refs = tuple(r for r in a.references.split(",") if r)
    for r in refs:
        if r not in REFERENCES:
            raise MazeError(f"unknown reference {r!r} (choose from {', '.join(REFERENCES)})")
    parse_attacks(a.attack)
    sizes, walls = _ints(a.size, "--size", 2), _ints(a.walls, "--walls", 0)
    threats, jobs = tuple(parse_threats(a.threats)), a.jobs or min(2, available_cores())
    Path(a.out).mkdir(parents=True, exist_ok=True)  # an unwritable --out fails now, not after the run
    outcomes, t0 = [], time.monotonic()
    for size in sizes:
        cfg = Config(size, a.density, a.mazes, walls, threats, a.seed, a.heuristic, refs, a.attack,
                     not a.same_step_walls)
        t1 = time.monotonic()
        with _bar(a.mazes, f"{size}x{size}") as bar:
            outcomes.append(run_experiment(cfg, jobs, bar.update))
        print(f"# {size}x{size}: {a.mazes} mazes in {time.monotonic() - t1:.1f} s ({jobs} processes)",
              file=sys.stderr)
    written = write_outputs(outcomes, Path(a.out), plots=not a.no_plots)
    print(to_markdown([r for o in outcomes for r in o.rows()]), end="")
    print(f"wall time {time.monotonic() - t0:.1f} s; wrote {', '.join(str(p) for p in written)}")


def _build_table(a: argparse.Namespace) -> None:
    from .table_build import PRESETS, build_table
    from .table_online import build_online_table
    jobs = []
    if a.shipped:
        jobs = [(name, "paper", name) for name in PRESETS] + \
               [(t.online_table, "online", t.name) for t in THREATS.values()]
    elif a.algorithm == "paper":
        jobs = [(None, "paper", a.preset)]
    else:
        jobs = [(None, "online", a.threat)]
    (Path(a.out) if a.shipped else Path(a.out).parent).mkdir(parents=True, exist_ok=True)  # fail early
    for name, algorithm, key in jobs:
        out = Path(a.out) / f"{name}.json" if a.shipped else Path(a.out)
        with _bar(a.mazes, str(out.name)) as bar:
            if algorithm == "paper":
                p = dict(PRESETS[key])
                p.update({k: v for k, v in (("heuristic", a.heuristic), ("threshold", a.threshold),
                                             ("keep", a.keep)) if v is not None and not a.shipped})
                table = build_table(a.mazes, a.size, a.density, p["heuristic"], p["threshold"], p["keep"],
                                    a.seed, a.reflect, bar.update)
            else:
                t = THREATS[key]
                table = build_online_table(a.mazes, a.size, a.density, t.model_heuristic, t.predictor_name,
                                           a.seed, reflect=a.reflect, validation=a.validation,
                                           progress=bar.update)
        save_table(table, out)
        print(f"{out}: {len(table)} windows ({table.params.get('algorithm')})")


def _validate(grid: Grid, from_options: bool, where: str = "") -> None:
    """Start and goal usable: a bad value when the options set them, else the file's fault."""
    try:
        grid.validate()
    except MazeError as exc:
        raise (MazeError if from_options else MazeFileError)(f"{where}{exc}") from None


def _load_grid(a: argparse.Namespace) -> Grid:
    if a.map:
        grid = load_maze(a.map)
        start, goal = _xy(a.start, "--start"), _xy(a.goal, "--goal")
        if start or goal:
            if (start is None and grid.start < 0) or (goal is None and grid.goal < 0):
                raise MazeError(f"{a.map} has no start or goal of its own: give both --start and --goal")
            grid.set_endpoints(start or grid.xy(grid.start), goal or grid.xy(grid.goal))
        _validate(grid, bool(start or goal))
        return grid
    if a.start or a.goal:
        raise MazeError("--start and --goal need --map (a random maze places its own)")
    grid = random_maze(a.size, a.density, random.Random(f"maze:{a.seed}:{a.size}:{a.index}"))
    grid.validate()
    return grid


def _attack_one(grid: Grid, threat: str, k: int, heuristic: str, table: WindowTable | None, mode: str):
    agent = DStarLite(grid, heuristic)
    if mode == "lookahead":
        return agent, run_lookahead_attack(agent, THREATS[threat], k)
    predict = THREATS[threat].predictor(heuristic, grid.width, avoid_back=mode == "improved")
    return agent, run_online_attack(agent, predict, table, k)


def _draw(a: argparse.Namespace) -> None:
    from .plots import draw_maze
    threat = a.threat
    grid = _load_grid(a)
    agent, r = _attack_one(grid, threat, a.walls, a.heuristic, _table_for(threat, a.attack, a.table), a.attack)
    marks = {c: "+" for c in r.path} | {c: "X" for c in r.walls}
    print(format_ascii(grid, marks), end="")
    inc = "goal unreachable" if r.cost is None else f"+{r.increase} steps"
    print(f"initial {r.initial_cost} steps, attacked {inc}, walls {[grid.xy(c) for c in r.walls]}")
    if a.out:
        draw_maze(grid, agent.planned_path() or [], r.path, r.walls, a.out, f"{threat}, k={a.walls}: {inc}")
        print(f"wrote {a.out}")


def _run(a: argparse.Namespace) -> None:
    threats = parse_threats(a.threat)
    if a.scen and (a.start or a.goal):
        raise MazeError("--start and --goal conflict with --scen (each scenario has its own)")
    base = load_maze(a.map)
    scenarios = read_scen(a.scen)[:a.limit] if a.scen else [None]
    tables = {t: _table_for(t, a.attack, a.table) for t in threats}
    print("scenario,threat,walls,initial_cost,cost,success,walls_placed")
    for n, s in enumerate(scenarios):
        grid = base.copy()
        from_options = s is None and bool(a.start or a.goal)
        if s is not None:
            if (s.width, s.height) != (grid.width, grid.height):
                raise MazeFileError(f"scenario {n} is for a {s.width}x{s.height} map, "
                                    f"map is {grid.width}x{grid.height}")
            try:
                grid.set_endpoints(s.start, s.goal)
            except MazeError as exc:
                raise MazeFileError(f"scenario {n}: {exc}") from None
        elif from_options:
            start, goal = _xy(a.start, "--start"), _xy(a.goal, "--goal")
            if (start is None and grid.start < 0) or (goal is None and grid.goal < 0):
                raise MazeError(f"{a.map} has no start or goal of its own: give both --start and --goal")
            grid.set_endpoints(start or grid.xy(grid.start), goal or grid.xy(grid.goal))
        _validate(grid, from_options, f"scenario {n}: " if s is not None else "")
        for t in threats:
            _, r = _attack_one(grid, t, a.walls, a.heuristic, tables[t], a.attack)
            cost = "unreachable" if r.cost is None else r.cost
            print(f"{n},{t},{a.walls},{r.initial_cost},{cost},{int(r.success)},{len(r.walls)}")


def _generate(a: argparse.Namespace) -> None:
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    scen = []
    for i in range(a.count):
        grid = random_maze(a.size, a.density, random.Random(f"maze:{a.seed}:{a.size}:{i}"))
        name = f"maze-{a.size}-{a.seed}-{i:04d}"
        if a.format == "ascii":
            (out / f"{name}.txt").write_text(format_ascii(grid))
        else:
            (out / f"{name}.map").write_text(format_map(grid))
            from .search import bfs_distance
            scen.append(Scenario(0, f"{name}.map", grid.width, grid.height, grid.xy(grid.start),
                                 grid.xy(grid.goal), bfs_distance(grid, grid.start, grid.goal)))
            (out / f"{name}.scen").write_text(format_scen(scen[-1:]))
    print(f"wrote {a.count} mazes to {out}")


def build_parser() -> argparse.ArgumentParser:
    """Every value is checked here, so a bad one is refused even where it would go unused."""
    from .table_build import PRESETS

    p = _Parser(prog=PROG, description="Online window attack on a D* Lite agent in mazes.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    size, count, index = _integer(2), _integer(1), _integer(0)

    e = sub.add_parser("experiment", help="success rates over many random mazes (CSV, Markdown, PNGs)")
    e.add_argument("--size", default="15", help="maze side, or a list like 15,31,63")
    e.add_argument("--density", type=_fraction, default=0.25)
    e.add_argument("--mazes", type=count, default=1000)
    e.add_argument("--walls", default="1,2", help="wall budgets k, e.g. 1,2")
    e.add_argument("--threats", type=_threat_list, default="informed,agent-heuristic,blackbox")
    e.add_argument("--references", default="random,optimal",
                   help="comma list of random, optimal, optimal-upfront, optimal-online, no-table, "
                        "exact (the proven optimum, k <= 2), exact-one-per-step (the same with one wall per step) "
                        "('' for none)")
    e.add_argument("--attack", default="lookahead",
                   help="comma list of lookahead (simulates the agent, default), improved (online-replay "
                        "tables), paper (Algorithm 1 tables); both = improved,paper; the first names the rows")
    e.add_argument("--same-step-walls", action="store_true",
                   help="lookahead: allow a second wall at the step of the first (as the optimal-online bound)")
    e.add_argument("--heuristic", default="euclidean", choices=HEURISTICS, help="agent heuristic")
    e.add_argument("--seed", type=_integer(), default=0)
    e.add_argument("--jobs", type=count, default=None, help="worker processes (default: min(2, CPUs))")
    e.add_argument("--no-plots", action="store_true")
    e.add_argument("--out", type=_text, required=True)
    e.set_defaults(func=_experiment)

    b = sub.add_parser("build-table", help="build a window table (Algorithm 1 or online replay)")
    b.add_argument("--algorithm", default="paper", choices=("paper", "online"),
                   help="paper (Algorithm 1) or online (replay)")
    b.add_argument("--preset", default="euclidean-t0-k231", choices=tuple(PRESETS), help="paper presets")
    b.add_argument("--threat", type=_threat, default="informed", help="threat model the online table is for")
    b.add_argument("--heuristic", choices=HEURISTICS)
    b.add_argument("--threshold", type=index)
    b.add_argument("--keep", type=index)
    b.add_argument("--mazes", type=count, default=500)
    b.add_argument("--validation", type=index, default=300, help="online: validation mazes for the cut-off")
    b.add_argument("--size", type=size, default=15)
    b.add_argument("--density", type=_fraction, default=0.25)
    b.add_argument("--seed", type=_integer(), default=0)
    b.add_argument("--reflect", action="store_true", help="windows equivalent under reflection too")
    b.add_argument("--shipped", action="store_true", help="rebuild all shipped tables into the --out directory")
    b.add_argument("--out", type=_text, required=True)
    b.set_defaults(func=_build_table)

    for name, func, text in (("draw", _draw, "attack one maze, print it and optionally draw a PNG"),
                             ("run", _run, "attack a .map/.txt maze for each scenario of a .scen file")):
        d = sub.add_parser(name, help=text)
        d.add_argument("--map", type=_text, required=name == "run", help="Moving AI .map or ASCII maze file")
        d.add_argument("--start", help="x,y (overrides the file)")
        d.add_argument("--goal", help="x,y (overrides the file)")
        if name == "draw":
            d.add_argument("--threat", type=_threat, default="informed")
        else:
            d.add_argument("--threat", type=_threat_list, default="informed,agent-heuristic,blackbox")
        d.add_argument("--walls", type=index, default=2)
        d.add_argument("--heuristic", default="euclidean", choices=HEURISTICS)
        d.add_argument("--attack", default="lookahead", choices=("lookahead", "improved", "paper"))
        d.add_argument("--table", type=_text, help="window table JSON (instead of the shipped one)")
        if name == "draw":
            d.add_argument("--size", type=size, default=15)
            d.add_argument("--density", type=_fraction, default=0.25)
            d.add_argument("--seed", type=_integer(), default=0)
            d.add_argument("--index", type=index, default=0, help="maze number within the seed")
            d.add_argument("--out", type=_text, help="PNG file")
        else:
            d.add_argument("--scen", type=_text, help="Moving AI .scen file")
            d.add_argument("--limit", type=count, default=None, help="first N scenarios only")
        d.set_defaults(func=func)

    g = sub.add_parser("generate", help="write random mazes as Moving AI .map/.scen or ASCII")
    g.add_argument("--size", type=size, default=15)
    g.add_argument("--density", type=_fraction, default=0.25)
    g.add_argument("--seed", type=_integer(), default=0)
    g.add_argument("--count", type=count, default=1)
    g.add_argument("--format", default="map", choices=("map", "ascii"))
    g.add_argument("--out", type=_text, required=True)
    g.set_defaults(func=_generate)
    return p


def main(argv: list[str] | None = None) -> None:
    try:
        args = build_parser().parse_args(argv)
        args.func(args)
    except MazeFileError as exc:  # before MazeError, its base
        exit_on(TranslateError(str(exc)), f"{PROG}: error")
    except MazeError as exc:
        exit_on(UsageError(str(exc)), f"{PROG}: error")
    except OSError as exc:  # inputs are read as MazeFileError, so this is an output
        where = f"cannot write {exc.filename}: {exc.strerror}" if exc.filename and exc.strerror else str(exc)
        exit_on(OutputError(where), f"{PROG}: error")
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        sys.exit(INTERRUPTED)
