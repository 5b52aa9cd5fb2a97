"""Shared settings of the lab experiments: benchmarks, suites, agents, attack methods, limits, environments.

Every setting has a default here and can be overridden by an environment variable (``ADV_EXP_*``), so that
Slurm step jobs, which re-run the experiment script with only a step name, see the same configuration as the
command that submitted them (the variables are exported to the jobs, see ``slurm_env.py``).
"""

from __future__ import annotations

import csv
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from adversarial_translate.adversary.core.spec import non_negative_int, positive_float, positive_int, split_pairs
from adversarial_translate.adversary.threat_model import THREAT_KEYS
from adversarial_translate.benchmarks import benchmarks_root as find_benchmarks
from adversarial_translate.errors import UsageError, exit_on
from adversarial_translate.resources import available_cores

EXPERIMENTS_DIR = Path(__file__).resolve().parent
REPO = EXPERIMENTS_DIR.parent
DRIVER = REPO / "fast-downward.py"
DATA_DIR = EXPERIMENTS_DIR / "data"  # gitignored; lab's default data dir for scripts in this folder
EXAMPLES = REPO / "examples"

#: The 7 domains of the paper's Fast Downward evaluation, opt-track instances (Table 2, Figure 7, Table 4).
PAPER_SUITE = [
    "barman-opt14-strips",
    "floortile-opt14-strips",
    "hiking-opt14-strips",
    "tetris-opt14-strips",
    "airport",
    "openstacks-opt14-strips",
    "data-network-opt18-strips",
]

#: Table 2 of the paper: success rate (%) of the window heuristic with up to 4 removed operators.
PAPER_TABLE2 = {
    "barman-opt14-strips": 85.71,
    "floortile-opt14-strips": 95.00,
    "hiking-opt14-strips": 75.00,
    "tetris-opt14-strips": 70.59,
    "airport": 100.0,
    "openstacks-opt14-strips": 100.0,
    "data-network-opt18-strips": 41.67,
}

#: Agent configurations: name -> (FD driver options, FD component options).
AGENTS: dict[str, tuple[list[str], list[str]]] = {
    # The paper's agent: lazy greedy best-first search with FF and CEA and preferred operators.
    "ffcea": ([], ["--evaluator", "hff=ff()", "--evaluator", "hcea=cea()",
                   "--search", "lazy_greedy([hff, hcea], preferred=[hff, hcea])"]),
    "lama-first": (["--alias", "lama-first"], []),
    # lazy_greedy([ff()], preferred=[ff()]) with one FF evaluator (two would log two initial values).
    "lazy-greedy-ff": ([], ["--evaluator", "hff=ff()", "--search", "lazy_greedy([hff], preferred=[hff])"]),
    "optimal": ([], ["--search", "astar(lmcut())"]),
}

#: lab's limits on a run of FD's driver sit this far above FD's own (--overall-*-limit): a safety net.
LAB_TIME_SLACK_S = 60
LAB_MEMORY_SLACK_MIB = 1024

#: Attack methods known to the experiments. Methods that the installed adversary does not offer are skipped
#: with a warning (see ``available_methods``), so the exact methods of issue 5 plug in by name once they land.
KNOWN_METHODS = ["window", "random-plan", "bruteforce", "random", "exact", "landmark", "min-unsolvable"]
DEFAULT_METHODS = ["window", "random-plan", "bruteforce"]

#: Planner keys for the adversary's own planner (black box: not the agent's configuration).
DEFAULT_ADVERSARY_PLANNER = "planner-alias=lama-first"

#: FD exit codes lab 8.10 does not know, mapped to an outcome name (explained, i.e. not an error).
EXTRA_EXIT_CODES = {13: "search-unsolvable-within-bound"}

#: Outcome classes for the reports. Exit code -> class; anything else is "error".
OUTCOME_CLASSES = {
    0: "solved", 1: "solved", 2: "solved", 3: "solved",
    10: "unsolvable", 11: "unsolvable",
    12: "gave-up", 13: "gave-up", 20: "gave-up", 21: "gave-up", 22: "gave-up", 23: "gave-up", 24: "gave-up",
    -9: "gave-up", 247: "gave-up",  # killed by lab's limits (SIGKILL)
}

BASELINE_TSV = "agent-baseline-20s.tsv"

#: The threat model without keys (every operator, unit costs, any outcome): the grids' default.
NO_THREAT = "none"


@dataclass(frozen=True)
class Threat:
    """One threat-model key set of a grid (a dimension): its label and its (key, value) pairs."""

    label: str  # the keys as given, or "none"
    pairs: tuple[tuple[str, str], ...] = ()

    @property
    def is_none(self) -> bool:
        return not self.pairs

    def spec(self) -> str:
        """The keys as a piece of an ``--adversary`` SPEC."""
        return ",".join(f"{key}={value}" for key, value in self.pairs)

    def curve_options(self) -> list[str]:
        """The keys as ``robustness-curve`` options (``--keep solvable``)."""
        return [part for key, value in self.pairs for part in (f"--{key}", value)]


def parse_threat(text: str) -> Threat:
    """``keep=solvable,surface=(drive-truck * * *)`` (or ``none``), checked by the adversary's own threat-model
    keys; files are made absolute, since runs start in their own directories."""
    text = text.strip()
    if text in ("", NO_THREAT):
        return Threat(NO_THREAT)
    keys = {key.name: key for key in THREAT_KEYS}
    pairs, labels = [], []
    for name, value in split_pairs(text):
        if name not in keys:
            raise ValueError(f"unknown threat-model key {name!r} in {text!r}; valid keys: {', '.join(keys)}")
        if name in dict(pairs):
            raise ValueError(f"threat-model key {name!r} given twice in {text!r}")
        try:
            keys[name].parse(value)
        except ValueError as error:
            raise ValueError(f"bad value for {name} in {text!r}: {error}") from None
        labels.append(f"{name}={value}")
        if name.endswith("-file"):
            if not Path(value).is_file():
                raise ValueError(f"{name}: no file {value!r}")
            value = str(Path(value).resolve())
        pairs.append((name, value))
    return Threat(",".join(labels), tuple(pairs))


def parse_threats(texts: list[str]) -> list[Threat]:
    """Each text a threat model of the grid; the same one twice is an error."""
    threats = [parse_threat(text) for text in texts]
    labels = [threat.label for threat in threats]
    twice = next((label for i, label in enumerate(labels) if label in labels[:i]), None)
    if twice is not None:
        raise ValueError(f"threat model {twice!r} given twice")
    return threats


def _env(name: str, default: str) -> str:
    return os.environ.get(f"ADV_EXP_{name}", default)


def _env_list(name: str, default: list[str], separator: str = ",") -> list[str]:
    value = os.environ.get(f"ADV_EXP_{name}")
    return [item.strip() for item in value.split(separator) if item.strip()] if value else list(default)


@dataclass
class Settings:
    """The knobs of an experiment grid, read from ``ADV_EXP_*`` environment variables."""

    suite: list[str]
    budgets: list[int]
    methods: list[str]
    agents: list[str]
    time_limit: int
    memory_limit: int  # MiB
    attack_share: float  # share of the time limit the attack may use
    adversary_planner: str
    tasks_per_domain: int  # 0: all tasks
    baseline_time: float  # keep only tasks the unattacked agent solves within this time (0: no filter)
    processes: int
    environment: str  # "local" or "slurm"
    jobs: int  # parallel planner calls inside one attack
    threats: list[Threat]  # threat models, each a dimension of the grid (";"-separated in ADV_EXP_THREATS)

    def as_property(self) -> dict:
        """The settings as JSON data for the experiment's properties (threat models by label)."""
        return {k: [t.label for t in v] if k == "threats" else v for k, v in vars(self).items()}

    @classmethod
    def from_env(cls, **defaults: object) -> "Settings":
        """Settings from the environment, with per-script defaults (e.g. the smoke experiment's)."""
        d = {
            "suite": PAPER_SUITE, "budgets": list(range(0, 11)), "methods": DEFAULT_METHODS, "agents": ["ffcea"],
            "time_limit": 300, "memory_limit": 3584, "attack_share": 0.5,
            "adversary_planner": DEFAULT_ADVERSARY_PLANNER, "tasks_per_domain": 0, "baseline_time": 0.0,
            "processes": available_cores(), "environment": "local", "jobs": 1, "threats": [NO_THREAT],
        }
        d.update(defaults)
        try:
            return cls(
                suite=_env_list("SUITE", d["suite"]),
                budgets=sorted({non_negative_int(k) for k in _env_list("BUDGETS", [str(k) for k in d["budgets"]])}),
                methods=_env_list("METHODS", d["methods"]),
                agents=_env_list("AGENTS", d["agents"]),
                time_limit=positive_int(_env("TIME_LIMIT", str(d["time_limit"]))),
                memory_limit=positive_int(_env("MEMORY_LIMIT", str(d["memory_limit"]))),
                attack_share=_share(_env("ATTACK_SHARE", str(d["attack_share"]))),
                adversary_planner=_env("ADVERSARY_PLANNER", str(d["adversary_planner"])),
                tasks_per_domain=non_negative_int(_env("TASKS_PER_DOMAIN", str(d["tasks_per_domain"]))),
                baseline_time=_non_negative_float(_env("BASELINE_TIME", str(d["baseline_time"]))),
                processes=positive_int(_env("PROCESSES", str(d["processes"]))),
                environment=_env("ENVIRONMENT", str(d["environment"])),
                jobs=positive_int(_env("JOBS", str(d["jobs"]))),
                threats=parse_threats(_env_list("THREATS", d["threats"], separator=";")),
            )
        except ValueError as error:  # the validators name the bad value
            exit_on(UsageError(f"bad experiment setting: {error}"), "experiments")


def _share(text: str) -> float:
    value = positive_float(text)
    if value > 1:
        raise ValueError(f"the attack share must be in (0, 1], got {text!r}")
    return value


def _non_negative_float(text: str) -> float:
    return 0.0 if text.strip() in ("0", "0.0") else positive_float(text)


def benchmarks_root() -> Path:
    """DOWNWARD_BENCHMARKS (lab's convention), else ../shared/benchmarks beside the repository."""
    root = find_benchmarks()
    if root is not None:
        return root
    sys.exit("No benchmarks: set DOWNWARD_BENCHMARKS to a Fast Downward benchmark collection")


def available_methods(wanted: list[str]) -> list[str]:
    """The wanted methods that the installed adversary offers (others are skipped, with a message)."""
    from adversarial_translate.adversary import methods as registry

    offered = set(registry.METHOD_NAMES)
    kept = [m for m in wanted if m in offered]
    for missing in sorted(set(wanted) - offered):
        print(f"experiments: method {missing!r} is not available in this checkout; skipped", file=sys.stderr)
    return kept


def read_baseline(root: Path, agent: str = "ffcea") -> dict[tuple[str, str], float]:
    """(domain, problem) -> time in seconds for the tasks the unattacked agent solved (shared TSV)."""
    path = root / BASELINE_TSV
    if not path.is_file():
        return {}
    with path.open(newline="") as f:
        return {(row["domain"], row["problem"]): float(row["time_s"])
                for row in csv.DictReader(f, delimiter="\t")
                if row["config"] == agent and row["solved"] == "1"}


def select_problems(root: Path, domain: str, settings: Settings, agent: str = "ffcea") -> list[str] | None:
    """Problem names of *domain* for the grid: the fastest ones the agent solves, or None for all of them."""
    if settings.baseline_time <= 0 and settings.tasks_per_domain <= 0:
        return None
    times = {p: t for (d, p), t in read_baseline(root, agent).items() if d == domain}
    if settings.baseline_time > 0:
        times = {p: t for p, t in times.items() if t <= settings.baseline_time}
    ranked = sorted(times, key=lambda p: (times[p], p))
    return ranked[: settings.tasks_per_domain] if settings.tasks_per_domain > 0 else ranked
