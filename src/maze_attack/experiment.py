"""The D*Lite experiment: many fresh seeded mazes, every threat model and budget, references.

Mazes are seeded by (seed, size, index), so results do not depend on the number of processes.
"""
from __future__ import annotations

import multiprocessing
import random
from dataclasses import dataclass, field

from .attack import AttackResult, run_online_attack
from .dstar_lite import INF, DStarLite
from .exact import exact_optimum
from .grid import Grid, MazeError, random_maze
from .lookahead import run_lookahead_attack
from .references import optimal_online, optimal_upfront, random_walls
from .table import WindowTable, shipped_table
from .threats import THREATS

REFERENCES = ("random", "optimal", "optimal-upfront", "optimal-online", "no-table", "exact", "exact-one-per-step")
VARIANTS = ("lookahead", "improved", "paper")
ATTACKS = VARIANTS + ("both",)  # "both" is the older spelling of "improved,paper"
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
    attack: str = "lookahead"
    one_per_step: bool = True  # lookahead: at most one new wall per step, as in the paper

    def variants(self) -> tuple[str, ...]:
        """The attack variants to run, first one first (``attack`` is a comma list or "both")."""
        return parse_attacks(self.attack)

    def methods(self) -> list[tuple[str, str]]:
        """(row name, attack variant) for every attack row: the first variant's rows are named by
        the threat model alone, the others' get "-<variant>" (e.g. informed-paper)."""
        modes = self.variants()
        return [(t if m == modes[0] else f"{t}-{m}", m) for m in modes for t in self.threats]

    def predictor(self, name: str, width: int):
        mode = dict(self.methods())[name]
        return THREATS[threat_of(name)].predictor(self.heuristic, width, mode == "improved")


def parse_attacks(text: str) -> tuple[str, ...]:
    names = [v.strip() for v in text.split(",") if v.strip()]
    names = [n for v in names for n in (("improved", "paper") if v == "both" else (v,))]
    bad = [n for n in names if n not in VARIANTS]
    if not names or bad or len(set(names)) != len(names):
        raise MazeError(f"--attack must be a comma list of distinct {', '.join(ATTACKS)}, got {text!r}")
    return tuple(names)


def threat_of(name: str) -> str:
    """The threat model of a row name (informed-paper -> informed)."""
    for variant in VARIANTS:
        name = name.removesuffix(f"-{variant}")
    return name


def maze_for(cfg: Config, index: int) -> Grid:
    return random_maze(cfg.size, cfg.density, random.Random(f"maze:{cfg.seed}:{cfg.size}:{index}"))


def load_tables(cfg: Config) -> dict[str, WindowTable]:
    tables = {}
    for name, mode in cfg.methods():
        threat = THREATS[threat_of(name)]
        if mode != "lookahead":
            tables[name] = shipped_table(threat.online_table if mode == "improved" else threat.table)
    return tables


def attack_with(cfg: Config, tables: dict[str, WindowTable], name: str, agent: DStarLite, k: int) -> AttackResult:
    """Run the attack of row ``name`` (a threat model and a variant) on ``agent`` (not modified)."""
    if dict(cfg.methods())[name] == "lookahead":
        return run_lookahead_attack(agent, THREATS[threat_of(name)], k, cfg.one_per_step, track_predictions=True)
    return run_online_attack(agent, cfg.predictor(name, agent.width), tables[name], k, track_predictions=True)


def evaluate_maze(cfg: Config, tables: dict[str, WindowTable], index: int) -> dict[tuple[str, int], AttackResult]:
    """Every method and budget on maze ``index`` (all attacks start from one planned agent)."""
    grid = maze_for(cfg, index)
    agent = DStarLite(grid, cfg.heuristic)
    out: dict[tuple[str, int], AttackResult] = {}
    rng = random.Random(f"random-walls:{cfg.seed}:{cfg.size}:{index}")
    for k in cfg.walls:
        for name, _ in cfg.methods():
            out[name, k] = attack_with(cfg, tables, name, agent, k)
        refs = set(cfg.references)
        if "random" in refs:
            out["random", k] = random_walls(grid, k, rng)
        if refs & {"optimal", "optimal-upfront", "optimal-online"}:
            up, on = optimal_upfront(grid, k), optimal_online(agent, k)
            out["optimal-upfront", k], out["optimal-online", k] = up, on
            out["optimal", k] = max(up, on, key=lambda r: float("inf") if r.cost is None else r.cost)
        for name in refs & {"exact", "exact-one-per-step"}:  # proven optima; their walls are not kept
            best = exact_optimum(agent, k, one_per_step=name != "exact")
            out[name, k] = AttackResult(int(agent.cost_to_go()), None if best == INF else int(best))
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
            paper = PAPER.get((threat_of(name), k))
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
    cfg.variants()  # a bad --attack fails before any work
    if {"exact", "exact-one-per-step"} & set(cfg.references) and max(cfg.walls) > 2:
        raise MazeError("the exact reference is implemented for up to 2 walls")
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
