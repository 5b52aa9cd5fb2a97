"""Command-line options of every command: bad numbers, missing values, unknown and dropped options.

A command is described by its base command line (small, so a valid run is short) and, per
option, values that must work and values that must be refused; the mutated command line says
which exit code it must end with when an argparse-level mistake or a refused value was planted.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Callable

from adversarial_translate.errors import code

from .cases import Case, air_cargo
from .spec_mutators import FLOAT_BAD, INT_BAD, option_value

Items = list[list[str]]  # [flag] or [flag, value], in command-line order


@dataclass
class Opt:
    """One option: values that must work, values that must be refused, and with which code."""

    valid: list[str]
    invalid: list[str] = field(default_factory=list)
    bad_code: str = "DRIVER_INPUT_ERROR"
    applies: Callable[[dict[str, str]], bool] | None = None  # the refusal matters only if ...
    flag_only: bool = False  # a switch without a value
    codes: dict[str, str] = field(default_factory=dict)  # a refused value's own code, by value
    odd: list[str] = field(default_factory=list)  # values to try whose fate is not documented

    def code_of(self, value: str) -> int:
        return code(self.codes.get(value, self.bad_code))


@dataclass
class Command:
    target: str
    prefix: list[str]  # subcommand or positional arguments, before the options
    base: Items
    opts: dict[str, Opt]
    required: tuple[str, ...] = ()
    outputs: dict[str, str] = field(default_factory=dict)
    files: dict[str, bytes] = field(default_factory=dict)
    timeout: float = 45.0
    # Rules across options: the final values -> the name of the code they must give, or None.
    rules: tuple[Callable[[dict[str, str]], str | None], ...] = ()


def _last(items: Items) -> dict[str, str]:
    values: dict[str, str] = {}
    for item in items:
        values[item[0]] = item[1] if len(item) > 1 else ""
    return values


def mutate(rng: random.Random, command: Command,
           positional_junk: bool = True) -> tuple[list[str], list[str], int | None, bool]:
    """The mutated argv, what was done, the code it must end with (None: any documented one),
    and whether the code is open: an argparse-level mistake (unknown, value-less or dropped option)
    or a value whose fate is not documented was planted."""
    items: Items = [list(item) for item in command.base]
    extra: list[str] = []  # unknown options and stray words, right after the prefix
    what: list[str] = []
    for _ in range(rng.choice([1, 1, 1, 2])):
        roll = rng.random()
        if roll < 0.62 or not items:
            flag = rng.choice(list(command.opts))
            opt = command.opts[flag]
            if opt.flag_only:
                items.append([flag])
                what.append(f"{flag}")
                continue
            value, _ = option_value(rng, opt.valid + opt.odd, opt.invalid)
            items = [i for i in items if i[0] != flag] + [[flag, value]]
            what.append(f"{flag} {value!r}")
        elif roll < 0.72:
            with_value = [i for i in items if len(i) == 2]
            if with_value:
                victim = rng.choice(with_value)
                items.remove(victim)
                items.append([victim[0]])  # last, so nothing after it can pass for its value
                what.append(f"{victim[0]} without its value")
        elif roll < 0.8:
            extra.append(rng.choice(["--frobnicate", "--frobnicate=1", "-Q"]))
            what.append(f"unknown option {extra[-1]}")
        elif roll < 0.88 and command.required:
            flag = rng.choice(command.required)
            items = [i for i in items if i[0] != flag]
            what.append(f"{flag} dropped")
        elif roll < 0.93 and positional_junk:
            extra.append("extra-positional")
            what.append("extra positional argument")
        else:
            flag = rng.choice(list(command.opts))
            opt = command.opts[flag]
            if not opt.flag_only:
                items.insert(0, [flag, rng.choice(opt.valid)])
                what.append(f"{flag} given twice")
    final = _last(items)
    # From the final command line: a value-less option (the last item) or a dropped required one.
    valueless = [i for i in items if len(i) == 1 and i[0] in command.opts and not command.opts[i[0]].flag_only]
    usage = bool(extra or valueless or any(flag not in final for flag in command.required))
    codes = set()
    for flag, value in final.items():
        opt = command.opts.get(flag)
        if opt and not opt.flag_only and value in opt.invalid and (opt.applies is None or opt.applies(final)):
            codes.add(opt.code_of(value))
    codes |= {code(name) for name in (rule(final) for rule in command.rules) if name}
    expect = code("DRIVER_INPUT_ERROR") if usage else (codes.pop() if len(codes) == 1 else None)
    odd = any(value in command.opts[flag].odd for flag, value in final.items() if flag in command.opts)
    if odd and not usage:  # an undocumented value may decide the code first
        expect = None
    argv = [*command.prefix, *extra, *(token for item in items for token in item)]
    return argv, what, expect, usage or odd


def _p02() -> dict[str, bytes]:
    seed = air_cargo()
    return {"domain.pddl": seed.domain.encode(), "problem.pddl": seed.problem.encode(), "afile": b"a file\n"}


INT_POSITIVE = Opt(["1", "2"], INT_BAD + ["0"])
# Seconds: inf could mean "no limit", so only NaN, zero, negatives and non-numbers are certainly wrong.
SECONDS = Opt(["1", "2.5"], [v for v in FLOAT_BAD if "inf" not in v and v != "1e400"] + ["0", "-1"])


def build_window_table() -> Command:
    planners = ["astar(blind())", "astar(lmcut())", "lama-first"]
    bad_planners = ["astar(foo())", "astar(", "", "no-such-alias"]
    return Command(
        "build-window-table", [],
        [["--domain", "domain.pddl"], ["--derive-from", "problem.pddl"], ["--out", "table.json"], ["--tasks", "2"],
         ["--planner-time", "1"], ["--time-limit", "5"], ["--jobs", "1"], ["--quiet"]],
        {"--tasks": INT_POSITIVE, "--window": Opt(["2", "4"], INT_BAD + ["0"]),
         "--threshold": Opt(["0", "1"], ["abc", "1.5", "", "nan", "2_0", "\u0663"]),
         "--keep": Opt(["1", "5"], INT_BAD + ["0"]), "--jobs": INT_POSITIVE,
         "--seed": Opt(["0", "7", "-1"], ["abc", "1.5", "", "nan", "2_0", "\u0663"]),
         "--planner": Opt(planners, bad_planners), "--fallback": Opt(planners + ["none"], bad_planners),
         "--planner-time": SECONDS, "--goal-size": INT_POSITIVE, "--time-limit": SECONDS,
         "--search": Opt(["bfs", "astar", "gbfs"], ["foo", ""]), "--h": Opt(["blind", "ff"], ["foo", ""]),
         "--domain": Opt(["domain.pddl"], ["missing.pddl", ".", ""], bad_code="TRANSLATE_INPUT_ERROR"),
         "--derive-from": Opt(["problem.pddl"], ["missing.pddl", "."], bad_code="TRANSLATE_INPUT_ERROR",
                              applies=lambda v: "--problems" not in v),
         "--out": Opt(["table.json", "t2.json"], ["no-dir/table.json"]),
         "--quiet": Opt([], flag_only=True)},
        required=("--domain", "--out", "--derive-from"),
        outputs={"table.json": "json"}, files=_p02(), timeout=60.0)


def robustness_curve() -> Command:
    return Command(
        "robustness-curve", ["domain.pddl", "problem.pddl"],
        [["--max-k", "1"], ["--time-limit", "5"], ["--out", "curve"]],
        {"--max-k": Opt(["0", "1", "2"], INT_BAD), "--time-limit": SECONDS,
         "--planner": Opt(["astar(lmcut())", "astar(blind())"],
                          ["astar(foo())", "lazy_greedy([ff()])", "", "astar("]),
         "--out": Opt(["curve", "c2"], ["afile"], bad_code="TRANSLATE_INPUT_ERROR"),
         "--plot": Opt([], flag_only=True)},
        rules=(lambda v: "DRIVER_INPUT_ERROR" if "--plot" in v and "--out" not in v else None,),
        outputs={"curve/curve.json": "curve", "curve/curve.csv": "csv", "curve/curve.md": "text",
                 "curve/curve.png": "png"}, files=_p02(), timeout=60.0)


def make_robustness_suite() -> Command:
    """A one-task suite (air-cargo p02) attacked by cheap methods; the outputs of budget 1."""
    files = {f"suite/{name}": data for name, data in _p02().items() if name != "afile"}
    files["suite/p02.pddl"] = files.pop("suite/problem.pddl")
    files["afile"] = b"a file\n"
    return Command(
        "make-robustness-suite", ["suite"],
        [["--k", "1"], ["--spec", "method=landmark"], ["--out", "out"], ["--time-limit", "5"]],
        {"--k": Opt(["1", "1,2", "0,1"], [v for v in INT_BAD if v != "--"]), "--jobs": INT_POSITIVE,
         "--time-limit": SECONDS, "--memory-limit": Opt(["4096"], [v for v in INT_BAD if v != "--"] + ["0"]),
         "--spec": Opt(["method=landmark", "method=random", "method=random,pddl=positive"],
                       ["k=1", "method=nosuch", "seed=x", "pddl=sideways"]),
         "--out": Opt(["out"], ["afile"], bad_code="TRANSLATE_INPUT_ERROR"), "--only": Opt(["p02"], [])},
        required=("--out",),
        outputs={"out/suite-k1/p02.pddl": "pddl", "out/suite-k1/domain.pddl": "pddl"}, files=files, timeout=60.0)


def driver() -> Command:
    """FD's driver options beside ours; FD answers malformed limits with 36 itself."""
    limit = Opt(["20s", "1m"], ["abc", "-1", "", "1x", "nan"])
    # FD's own argparse refuses a malformed memory limit with its usage and 2: the exit-code check's
    # business, so these values set no expected code.
    memory = Opt(["2G", "3000M"], odd=["abc", "", "1Q", "-5M"])
    return Command(
        "driver", [],
        [["--overall-time-limit", "20s"], ["--keep-sas-file"], ["--adversary", "k=1"]],
        {"--overall-time-limit": limit, "--translate-time-limit": limit, "--search-time-limit": limit,
         "--overall-memory-limit": memory, "--translate-memory-limit": memory,
         "--adversary": Opt(["k=1", "k=2,method=landmark"], ["", "k=-1", "method=random"]),
         "--adversary-report": Opt(["report.json", "adversary.json"], ["no-dir/report.json", "afile/r.json"]),
         "--adversary-pddl": Opt(["attacked", "attacked/deeper"], ["afile"]),
         "--plan-file": Opt(["plan", "sas_plan"], []),
         "--keep-sas-file": Opt([], flag_only=True), "--translate": Opt([], flag_only=True)},
        outputs={"output.sas": "sas", "adversary.json": "report", "sas_plan": "plan",
                 **{f"{d}/{n}.pddl": "pddl" for d in ("attacked", "attacked/deeper") for n in ("domain", "problem")}},
        files=_p02())


def driver_case(rng: random.Random, case_id: str) -> Case:
    """The driver's options, then the task and the agent's search (sometimes odd on purpose).

    FD reads a value-less option's neighbour as its value and positionals as input files, so
    argparse-level mistakes have no one right answer here: only refused values set the code."""
    command = driver()
    argv, what, expect, usage = mutate(rng, command, positional_junk=False)  # usage: the code is open
    if usage:
        expect = None
    ours = [a.split("=", 1)[0] for a in argv if a.split("=", 1)[0] in ("--adversary", "--adversary-report", "--adversary-pddl")]
    twice = len(ours) != len(set(ours))  # our options are split off first: given twice is 36 before all else
    if twice:
        expect = code("DRIVER_INPUT_ERROR")
    tail = ["domain.pddl", "problem.pddl", "--search", "astar(blind())"]
    roll = rng.random()
    if roll < 0.1:
        tail = ["output.sas", "--search", "astar(blind())"]  # an attack on a SAS input: refused
        command.files["output.sas"] = b"begin_version\n3\nend_version\n"
        expect = expect if twice else None if usage or "--translate" in argv else code("DRIVER_INPUT_ERROR")
        what.append("--adversary with a SAS input")
    elif roll < 0.2:
        option = rng.choice(["--foo", "--sas-file", "--invariant-generation-max-time", "--relaxed"])
        tail += ["--translate-options", option]
        what.append(f"translator option {option}")
        if option == "--sas-file" and not usage:  # FD's driver wants it as its own option
            expect = code("DRIVER_INPUT_ERROR")
        elif option != "--relaxed" and expect is None and not usage and not twice:
            expect = code("TRANSLATE_INPUT_ERROR")
    elif roll < 0.25:
        tail = ["domain.pddl", "problem.pddl"]
        what.append("no search")
        expect = expect if twice else None
    outputs = dict(command.outputs)
    values = _last([argv[i:i + 2] for i in range(len(argv)) if argv[i].startswith("--")])
    report = values.get("--adversary-report", "")
    if report and not report.startswith("-") and "/" not in report:
        outputs[report] = "report"
    return Case(case_id, "options", "driver", argv + tail, dict(command.files), outputs, ["driver", *what], expect,
                subprocess=rng.random() < 0.2, pddl=("domain.pddl", "problem.pddl"))


def command_case(rng: random.Random, case_id: str, command: Command, family: str = "options") -> Case:
    argv, what, expect, _ = mutate(rng, command)
    return Case(case_id, family, command.target, argv, dict(command.files), dict(command.outputs),
                [" ".join(command.prefix[:1]) or command.target, *what], expect,
                subprocess=rng.random() < 0.1, timeout=command.timeout, pddl=("domain.pddl", "problem.pddl"))
