"""Case families of the planning side: SPEC strings, PDDL, window tables, and whole driver runs.

Each family draws from the case's generator and returns a Case: the files for its run directory,
the command line of a real entry point, and the exit code a planted invalid input must give.
Attacks are kept short (small tasks, small time limits) so thousands of cases fit in minutes.
"""

from __future__ import annotations

import json
import random

from adversarial_translate.errors import code

from . import data_mutators, pddl_mutators, spec_mutators
from .cases import P02_OPERATORS, WINDOW_TABLE, Case, PddlSeed, air_cargo, pddl_seeds

# Attacks that finish in a fraction of a second on the seed tasks (a mutated domain has no shipped
# window table, so `window` is given a tiny training budget).
CHEAP_SPECS = ["k=1,method=random", "k=2,method=landmark", "k=1", "k=1,method=bruteforce,time-limit=3",
               "k=2,method=exact,time-limit=3", "k=1,method=min-unsolvable,time-limit=3",
               "k=1,method=window,cut=none,tasks=2,time-limit=3", "k=3,method=random-plan,time-limit=3",
               "k=0,method=list"]
AGENT_SEARCHES = ["astar(blind())", "astar(lmcut())", "lazy_greedy([ff()], preferred=[ff()])", "astar(hmax())"]
DRIVER_LIMITS = ["--overall-time-limit", "20s"]
ADVERSARY_TIME = "10"  # what the driver passes the translator as --adversary-time-limit


def _translator_argv(spec: str, domain: str = "domain.pddl", problem: str = "problem.pddl") -> list[str]:
    return ["--adversary", spec, "--adversary-report", "adversary.json", "--adversary-time-limit",
            ADVERSARY_TIME, "--", domain, problem, "--sas-file", "output.sas"]


def _driver_argv(spec: str, search: str, domain: str = "domain.pddl", problem: str = "problem.pddl") -> list[str]:
    return [*DRIVER_LIMITS, "--keep-sas-file", "--adversary", spec, domain, problem, "--search", search]


def _attack_case(rng: random.Random, case_id: str, family: str, spec: str, files: dict,
                 what: list[str], expect: int | None, small: bool = True) -> Case:
    """Translator (most), driver (some) or a subprocess (a few), all writing output.sas and a report."""
    roll = rng.random()
    if roll < 0.15:
        search = rng.choice(AGENT_SEARCHES)
        return Case(case_id, family, "driver", _driver_argv(spec, search), files,
                    {"output.sas": "sas", "adversary.json": "report", "sas_plan": "plan"}, what + [f"agent {search}"],
                    expect, subprocess=rng.random() < 0.2, claims_checked=small,
                    pddl=("domain.pddl", "problem.pddl"))
    return Case(case_id, family, "translator", _translator_argv(spec), files,
                {"output.sas": "sas", "adversary.json": "report"}, what, expect,
                subprocess=roll > 0.96, claims_checked=small, pddl=("domain.pddl", "problem.pddl"))


def _p02_files() -> dict:
    seed = air_cargo()
    return {"domain.pddl": seed.domain.encode(), "problem.pddl": seed.problem.encode()}


def spec_case(rng: random.Random, case_id: str) -> Case:
    """A fuzzed SPEC on air-cargo p02 (its operators for `ops=`, the shipped table for `table=`)."""
    from adversarial_translate.adversary.methods import METHOD_NAMES, method_keys

    from adversarial_translate.adversary.online.keys import OWN_KEYS

    keys = {m: [k.name for k in method_keys(m)] for m in METHOD_NAMES}
    keys["online"] = [k.name for k in OWN_KEYS] + ["keep", "planner-alias"]
    plan = "\n".join(rng.sample(P02_OPERATORS, rng.randrange(1, 4))) + "\n; cost = 3 (unit cost)\n"
    if rng.random() < 0.2:
        plan = rng.choice(["", "(no-such-op)\n", "\0\xff", "(load c1 p1 sfo"])
    files_for = {"table": ("table.json", WINDOW_TABLE.read_bytes()), "ops-file": ("plan.txt", plan.encode())}
    made = spec_mutators.spec(rng, list(METHOD_NAMES), keys, files_for)
    files = _p02_files() | made.files
    expect = code("DRIVER_INPUT_ERROR") if made.invalid else None
    return _attack_case(rng, case_id, "spec", made.text, files, [f"spec {made.text!r}", *made.what], expect)


def _pair(seed: PddlSeed, rng: random.Random) -> pddl_mutators.PddlMutation:
    return pddl_mutators.mutate(rng, seed.domain, seed.problem, code("TRANSLATE_INPUT_ERROR"))


def pddl_case(rng: random.Random, case_id: str) -> Case:
    """A mutated PDDL pair attacked with a cheap SPEC."""
    seeds = pddl_seeds()
    seed = rng.choices(seeds, weights=[5, 2] + [1.5] * (len(seeds) - 2))[0]
    mutation = _pair(seed, rng)
    spec = rng.choice(CHEAP_SPECS)
    files = {"domain.pddl": mutation.domain, "problem.pddl": mutation.problem}
    what = [f"seed {seed.name}", *mutation.what]
    if rng.random() < 0.1:  # our own commands read PDDL too, and must refuse it the same way
        if rng.random() < 0.5:
            argv = ["domain.pddl", "problem.pddl", "--max-k", "1", "--time-limit", "3", "--out", "curve"]
            return Case(case_id, "pddl", "robustness-curve", argv, files, {"curve/curve.json": "curve"}, what,
                        mutation.expect, claims_checked=seed.small, pddl=("domain.pddl", "problem.pddl"))
        argv = ["--domain", "domain.pddl", "--derive-from", "problem.pddl", "--out", "table.json", "--tasks", "2",
                "--planner-time", "1", "--time-limit", "3", "--jobs", "1", "--quiet"]
        return Case(case_id, "pddl", "build-window-table", argv, files, {"table.json": "json"}, what, mutation.expect)
    return _attack_case(rng, case_id, "pddl", spec, files, [*what, f"spec {spec}"], mutation.expect,
                        small=seed.small)


def table_case(rng: random.Random, case_id: str) -> Case:
    """The window method on p02 with a mutated copy of the shipped air-cargo table."""
    text = WINDOW_TABLE.read_text()
    required = {("format",): json.loads(text)["format"], ("schema_version",): 1}
    hot = (("parameters", "window"), ("windows", 0, "count"), ("windows", 0, "canonical", "ops"),
           ("windows", 0, "canonical", "states"), ("windows", 0, "canonical", "ops", 0), ("domain", "schema_hash"),
           ("attack", "search"), ("attack", "h"), ("windows",), ("domain", "constants"), ("windows", 0, "key"))
    data, what, refused = data_mutators.json_table(rng, text, required, hot)
    spec = "k=1,method=window,cut=none,table=table.json" + rng.choice(["", ",search=bfs,h=blind", ",select=plan"])
    files = _p02_files() | {"table.json": data}
    expect = code("DRIVER_INPUT_ERROR") if refused else None
    return _attack_case(rng, case_id, "table", spec, files, [f"table: {what}", f"spec {spec}"], expect)


# Whole runs: attacks strong enough to make the seed tasks unsolvable, so claims get checked.
STRONG_SPECS = ["k=2,method=landmark", "k=3", "k=2,method=exact,time-limit=5", "k=3,method=min-unsolvable,time-limit=5",
                "k=2,method=bruteforce,time-limit=5", "k=4,method=random,seed={seed}",
                "k=3,method=window,cut=none,tasks=2,time-limit=3"]


def driver_case(rng: random.Random, case_id: str) -> Case:
    """A whole driver run (translate, attack, search) of a seed task, sometimes lightly mutated."""
    seed = rng.choice(pddl_seeds())
    files: dict = {"domain.pddl": seed.domain.encode(), "problem.pddl": seed.problem.encode()}
    what = [f"seed {seed.name}"]
    if rng.random() < 0.3:
        mutation = _pair(seed, rng)
        files = {"domain.pddl": mutation.domain, "problem.pddl": mutation.problem}
        what += mutation.what
    spec = rng.choice(STRONG_SPECS).format(seed=rng.randrange(1000))
    if seed is air_cargo() and rng.random() < 0.2:
        spec = f"k=2,method=list,ops={''.join(rng.sample(P02_OPERATORS, 2))}"
    search = rng.choice(AGENT_SEARCHES)
    extra = rng.choice([[], [], ["--translate"], ["--search-time-limit", "5s"], ["--plan-file", "plan"]])
    argv = [*DRIVER_LIMITS, "--keep-sas-file", *extra, "--adversary", spec, "domain.pddl", "problem.pddl"]
    if "--translate" not in extra:
        argv += ["--search", search]
    plan = "plan" if "--plan-file" in extra else "sas_plan"
    outputs = {"output.sas": "sas", "adversary.json": "report", plan: "plan"}
    return Case(case_id, "driver", "driver", argv, files, outputs, what + [f"spec {spec}", f"agent {search}", *extra],
                None, subprocess=rng.random() < 0.3, claims_checked=seed.small, pddl=("domain.pddl", "problem.pddl"))
