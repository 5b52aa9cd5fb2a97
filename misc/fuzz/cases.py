"""What a fuzz case is, how its id makes it, and the seed inputs mutations start from.

A case's id is `SEED-INDEX`; its random generator is seeded with that id alone, so the same id
always makes the same files and command line, whatever ran before it.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from .pddl_mutators import FileInput

REPO = Path(__file__).resolve().parents[2]
AIR_CARGO = REPO / "examples" / "air-cargo"
WINDOW_TABLE = REPO / "src" / "translate" / "tables" / "air-cargo.json"
MAZE_TABLE = REPO / "src" / "maze_attack" / "tables" / "online-informed.json"

# Commands: how to run each in-process ("module:function") and as a subprocess (argv prefix).
ENTRY = {
    "driver": "adversarial_driver.main:main",
    "translator": "adversarial_translate.translator:main",
    "build-window-table": "adversarial_translate.commands.build_window_table:main",
    "robustness-curve": "adversarial_translate.commands.robustness_curve:main",
    "make-robustness-suite": "adversarial_translate.commands.make_robustness_suite:main",
    "maze-attack": "maze_attack.cli:main",
}
SCRIPT = {
    "driver": [str(REPO / "fast-downward.py")],
    "translator": ["-m", "adversarial_translate"],
    "build-window-table": [str(REPO / "build-window-table.py")],
    "robustness-curve": [str(REPO / "robustness-curve.py")],
    "make-robustness-suite": [str(REPO / "make-robustness-suite.py")],
    "maze-attack": [str(REPO / "maze-attack.py")],
}


@dataclass
class Case:
    """One run of one entry point on files written into a fresh directory."""

    id: str
    family: str
    target: str
    argv: list[str]
    files: dict[str, FileInput] = field(default_factory=dict)  # relative path -> bytes or marker
    outputs: dict[str, str] = field(default_factory=dict)  # relative path -> kind: sas, report, json, ...
    what: list[str] = field(default_factory=list)  # the mutations, for people
    expect: int | None = None  # the exit code a planted invalid input must give
    subprocess: bool = False
    timeout: float = 45.0
    claims_checked: bool = True  # verify unsolvability claims (small tasks only)
    pddl: tuple[str, str] | None = None  # domain and problem paths, for checking curve claims

    @property
    def command(self) -> list[str]:
        """The case as a shell command line (the subprocess form, run in its directory)."""
        return ["python", *SCRIPT[self.target], *self.argv]


def case_rng(case_id: str) -> random.Random:
    return random.Random(f"adversarial-downward fuzz {case_id}")


def parse_id(text: str) -> tuple[int, int]:
    """`SEED-INDEX` -> (seed, index); ValueError otherwise."""
    seed, _, index = text.partition("-")
    if not (seed.isdigit() and index.isdigit() and seed.isascii() and index.isascii()):
        raise ValueError(f"a case id is SEED-INDEX (two integers), got {text!r}")
    return int(seed), int(index)


@dataclass(frozen=True)
class PddlSeed:
    name: str
    domain: str
    problem: str
    small: bool  # blind search settles it in well under a second


_OWN_DOMAIN = """; Written for the fuzzer: conditional effects and a derived predicate in four lines of logic.
(define (domain lamps)
  (:requirements :strips :typing :conditional-effects :derived-predicates)
  (:types lamp)
  (:predicates (on ?l - lamp) (wired ?a ?b - lamp) (lit-all))
  (:derived (lit-all) (forall (?l - lamp) (on ?l)))
  (:action toggle
    :parameters (?l - lamp)
    :precondition (not (on ?l))
    :effect (and (on ?l) (forall (?m - lamp) (when (wired ?l ?m) (not (on ?m)))))))
"""
_OWN_PROBLEM = """(define (problem lamps-3)
  (:domain lamps)
  (:objects a b c - lamp)
  (:init (wired a b))
  (:goal (lit-all)))
"""


@lru_cache(maxsize=1)
def pddl_seeds() -> tuple[PddlSeed, ...]:
    """The tasks mutations start from: air cargo, the lamps task, and small IPC tasks if present."""
    from adversarial_translate.benchmarks import benchmarks_root

    seeds = [PddlSeed("air-cargo-p02", (AIR_CARGO / "domain.pddl").read_text(),
                      (AIR_CARGO / "p02.pddl").read_text(), True),
             PddlSeed("lamps", _OWN_DOMAIN, _OWN_PROBLEM, True)]
    root = benchmarks_root()
    for name, problem in (("gripper-prob01", "gripper/prob01.pddl"), ("blocks-4-0", "blocks/probBLOCKS-4-0.pddl")):
        if root is not None and (root / problem).is_file():
            seeds.append(PddlSeed(name, (root / problem).with_name("domain.pddl").read_text(),
                                  (root / problem).read_text(), True))
    return tuple(seeds)


def air_cargo() -> PddlSeed:
    return pddl_seeds()[0]


# Every grounded operator of air-cargo p02, for `ops=` values and plan files.
P02_OPERATORS = tuple(
    [f"(load {c} {p} {a})" for c in ("c1", "c2") for p in ("p1", "p2") for a in ("sfo", "jfk")]
    + [f"(unload {c} {p} {a})" for c in ("c1", "c2") for p in ("p1", "p2") for a in ("sfo", "jfk")]
    + [f"(fly {p} {a} {b})" for p in ("p1", "p2") for a, b in (("sfo", "jfk"), ("jfk", "sfo"))])
