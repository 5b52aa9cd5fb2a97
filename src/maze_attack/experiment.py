"""The D*Lite experiment: many fresh seeded mazes, every threat model and budget, references.

Mazes are seeded by (seed, size, index), so results do not depend on the number of processes.
"""
from __future__ import annotations

import multiprocessing
import random
from dataclasses import dataclass, field

from .attack import AttackResult, run_online_attack
from .dstar_lite import DStarLite
from .grid import Grid, MazeError, random_maze
from .references import optimal_online, optimal_upfront, random_walls
from .table import WindowTable, shipped_table
from .threats import THREATS

REFERENCES = ("random", "optimal", "optimal-upfront", "optimal-online", "no-table")
ATTACKS = ("improved", "paper", "both")
# Paper, section "D*Lite": success rate (%) and mean cost increase (steps) for k = 1, 2.
PAPER = {("informed", 1): (66.86, 2.48), ("informed", 2): (82.65, 4.62),
         ("agent-heuristic", 1): (57.53, 2.27), ("agent-heuristic", 2): (79.73, 4.44),
         ("blackbox", 1): (60.41, 2.53), ("blackbox", 2): (82.75, 5.48)}
COLUMNS = ("threat", "walls", "size", "density", "mazes", "success_rate", "mean_cost_increase",
           "mean_cost_increase_successful", "unreachable_rate", "mean_walls_placed",
           "prediction_accuracy", "attack", "paper_success_rate", "paper_mean_cost_increase")


@dataclass(frozen=True)
class Config:
    size: int = 15
    density: float = 0.25
    mazes: int = 1000
    walls: tuple[int, ...] = (1, 2)
    threats: tuple[str, ...] = ("informed", "agent-heuristic", "blackbox")
    seed: int = 0
    heuristic: str = "euclidean"
    references: tuple[str, ...] = ("random", "optimal")
    attack: str = "improved"

    def methods(self) -> list[tuple[str, str]]:
        """(row name, attack variant) for every attack row; "-paper" marks the paper-faithful one
        when both variants run."""
        modes = ("improved", "paper") if self.attack == "both" else (self.attack,)
        return [(t if m == modes[0] else f"{t}-paper", m) for m in modes for t in self.threats]

    def predictor(self, name: str, width: int):
        mode = dict(self.methods())[name]
        return THREATS[name.removesuffix("-paper")].predictor(self.heuristic, width, mode == "improved")


def maze_for(cfg: Config, index: int) -> Grid:
    return random_maze(cfg.size, cfg.density, random.Random(f"maze:{cfg.seed}:{cfg.size}:{index}"))


def load_tables(cfg: Config) -> dict[str, WindowTable]:
    tables = {}
    for name, mode in cfg.methods():
        threat = THREATS[name.removesuffix("-paper")]
        tables[name] = shipped_table(threat.online_table if mode == "improved" else threat.table)
    return tables


def evaluate_maze(cfg: Config, tables: dict[str, WindowTable], index: int) -> dict[tuple[str, int], AttackResult]:
    """Every method and budget on maze ``index`` (all attacks start from one planned agent)."""
    grid = maze_for(cfg, index)
    agent = DStarLite(grid, cfg.heuristic)
    out: dict[tuple[str, int], AttackResult] = {}
    rng = random.Random(f"random-walls:{cfg.seed}:{cfg.size}:{index}")
    for k in cfg.walls:
        for name, _ in cfg.methods():
            predict = cfg.predictor(name, grid.width)
            out[name, k] = run_online_attack(agent, predict, tables[name], k, track_predictions=True)
        refs = set(cfg.references)
        if "random" in refs:
            out["random", k] = random_walls(grid, k, rng)
        if refs & {"optimal", "optimal-upfront", "optimal-online"}:
            up, on = optimal_upfront(grid, k), optimal_online(agent, k)
            out["optimal-upfront", k], out["optimal-online", k] = up, on
            out["optimal", k] = max(up, on, key=lambda r: float("inf") if r.cost is None else r.cost)
        if "no-table" in refs:
            out["no-table", k] = run_online_attack(agent, THREATS["informed"].predictor(cfg.heuristic, 0), None, k)
    return out


@dataclass
class Tally:
    """Running sums for one (method, budget) row."""

    n: int = 0
    successes: int = 0
    unreachable: int = 0
    solvable: int = 0
    increase: int = 0
    success_solvable: int = 0
    success_increase: int = 0
    walls: int = 0
    predictions: int = 0
    correct: int = 0

    def add(self, r: AttackResult) -> None:
        self.n += 1
        self.successes += r.success
        self.walls += len(r.walls)
        self.predictions += r.predictions
        self.correct += r.correct_predictions
        if r.cost is None:
            self.unreachable += 1
        else:
            self.solvable += 1
            self.increase += r.increase
            if r.success:
                self.success_solvable += 1
                self.success_increase += r.increase


@dataclass
class Outcome:
    cfg: Config
    tallies: dict[tuple[str, int], Tally] = field(default_factory=dict)
    showcase: tuple[int, int] = (-1, -1)  # (maze index, increase) of the most attacked maze

    def rows(self) -> list[dict]:
        rows = []
        for (name, k), t in self.tallies.items():
            base = name.removesuffix("-paper")
            paper = PAPER.get((base, k))
            variant = dict(self.cfg.methods()).get(name, "")
            rows.append({
                "threat": name, "walls": k, "size": self.cfg.size, "density": self.cfg.density, "mazes": t.n,
                "success_rate": round(100 * t.successes / t.n, 2),
                "mean_cost_increase": round(t.increase / t.solvable, 2) if t.solvable else "",
                "mean_cost_increase_successful":
                    round(t.success_increase / t.success_solvable, 2) if t.success_solvable else "",
                "unreachable_rate": round(100 * t.unreachable / t.n, 2),
                "mean_walls_placed": round(t.walls / t.n, 3),
                "prediction_accuracy": round(100 * t.correct / t.predictions, 2) if t.predictions else "",
                "attack": variant,
                "paper_success_rate": paper[0] if paper else "",
                "paper_mean_cost_increase": paper[1] if paper else "",
            })
        order = {n: i for i, n in enumerate([m for m, _ in self.cfg.methods()] + list(REFERENCES))}
        return sorted(rows, key=lambda r: (order.get(r["threat"], 99), r["walls"]))


_WORKER: tuple[Config, dict[str, WindowTable]] | None = None


def _init_worker(cfg: Config) -> None:
    global _WORKER
    _WORKER = (cfg, load_tables(cfg))


def _work(index: int) -> tuple[int, dict[tuple[str, int], AttackResult]]:
    assert _WORKER is not None
    results = evaluate_maze(_WORKER[0], _WORKER[1], index)
    for r in results.values():  # paths are not needed by the parent; keep the pickles small
        r.path = []
    return index, results


def run_experiment(cfg: Config, jobs: int = 1, progress=None) -> Outcome:
    if cfg.mazes < 1:
        raise MazeError("--mazes must be >= 1")
    if any(k < 0 for k in cfg.walls):
        raise MazeError("wall budgets must be >= 0")
    outcome = Outcome(cfg)
    show = cfg.methods()[0][0] if cfg.methods() else None
    best = (-1, -1)
    if jobs > 1:
        ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
        with ctx.Pool(jobs, _init_worker, (cfg,)) as pool:
            stream = pool.imap_unordered(_work, range(cfg.mazes), chunksize=max(1, min(50, cfg.mazes // (8 * jobs))))
            best = _collect(outcome, stream, show, max(cfg.walls), progress)
    else:
        _init_worker(cfg)
        best = _collect(outcome, map(_work, range(cfg.mazes)), show, max(cfg.walls), progress)
    outcome.showcase = best
    return outcome


def _collect(outcome: Outcome, stream, show: str | None, kmax: int, progress) -> tuple[int, int]:
    best = (-1, -1)
    for index, results in stream:  # sums of integers: the arrival order does not matter
        for key, r in results.items():
            outcome.tallies.setdefault(key, Tally()).add(r)
        r = results.get((show, kmax))
        if r is not None and r.increase is not None and (r.increase > best[1] or
                                                         (r.increase == best[1] and index < best[0])):
            best = (index, r.increase)
        if progress:
            progress(1)
    return best
