"""The loop: make each case from its id, run it in a fresh directory, judge it, keep reproducers.

A case's directory gets the case's input files and a sentinel in every output file it may write,
so a failed run that touches one is caught. Violating cases are saved under OUT/repro/ID: the
inputs as they were before the run, the command (`cmd.sh` runs it in a copy), and its output.
"""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import sys
import tempfile
import time
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

from . import execute, invariants, maze_targets, options, targets
from .cases import REPO, SCRIPT, Case, case_rng
from .pddl_mutators import DIRECTORY, MISSING


def _options_case(rng, case_id: str) -> Case:
    roll = rng.random()
    if roll < 0.45:
        return options.driver_case(rng, case_id)
    command = (options.build_window_table() if roll < 0.65 else options.robustness_curve() if roll < 0.85
               else options.make_robustness_suite())
    return options.command_case(rng, case_id, command)


# family -> (weight, maker). Most cases are forked translator or maze runs of a fraction of a second.
FAMILIES: dict[str, tuple[float, Callable[..., Case]]] = {
    "spec": (30, targets.spec_case),
    "pddl": (24, targets.pddl_case),
    "table": (9, targets.table_case),
    "driver": (4, targets.driver_case),
    "maze-file": (15, maze_targets.file_case),
    "maze-options": (11, maze_targets.options_case),
    "options": (7, _options_case),
}


def make_case(case_id: str) -> Case:
    """The case with this id: its generator decides the family, then the family the rest."""
    rng = case_rng(case_id)
    names = list(FAMILIES)
    family = rng.choices(names, weights=[FAMILIES[n][0] for n in names])[0]
    return FAMILIES[family][1](rng, case_id)


def materialize(case: Case, run_dir: Path) -> None:
    """Write the case's inputs and a sentinel in each output it may write."""
    run_dir.mkdir(parents=True, exist_ok=True)
    for rel, data in case.files.items():
        path = run_dir / rel
        if data == MISSING:
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        if data == DIRECTORY:
            path.mkdir(exist_ok=True)
        else:
            path.write_bytes(data)
    for rel in case.outputs:
        path = run_dir / rel
        if rel in case.files or path.exists():
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(invariants.SENTINEL.format(id=case.id, path=rel))


@dataclass
class Outcome:
    id: str
    family: str
    target: str
    subprocess: bool
    code: int | None
    seconds: float
    violations: list[dict]
    claims: int
    confirmed: int
    unverified: int
    what: list[str]
    command: str


def run_case(case: Case, work: Path, env: dict[str, str] | None = None) -> tuple[Outcome, execute.Result]:
    case_dir = Path(tempfile.mkdtemp(prefix=f"{case.id}-", dir=work))
    run_dir = case_dir / "run"
    try:
        materialize(case, run_dir)
        before = invariants.snapshot(run_dir, case.outputs)
        env = {"XDG_CACHE_HOME": str(case_dir / "cache"), **(env or {})}
        run = execute.run_subprocess if case.subprocess else execute.run_inprocess
        result = run(case.target, case.argv, run_dir, case.timeout, env)
        verdict = invariants.check(case, result, run_dir, before)
    finally:
        shutil.rmtree(case_dir, ignore_errors=True)
    outcome = Outcome(case.id, case.family, case.target, case.subprocess, result.code, round(result.seconds, 3),
                      [asdict(v) for v in verdict.violations], verdict.claims, verdict.confirmed,
                      verdict.unverified, case.what, shlex.join(case.command))
    return outcome, result


def save_reproducer(case: Case, outcome: Outcome, result: execute.Result, out: Path) -> Path:
    """OUT/repro/ID: run/ (inputs as before the run), cmd.sh, case.json, stdout.txt, stderr.txt."""
    where = out / "repro" / case.id
    shutil.rmtree(where, ignore_errors=True)
    materialize(case, where / "run")
    (where / "stdout.txt").write_text(result.stdout)
    (where / "stderr.txt").write_text(result.stderr)
    (where / "case.json").write_text(json.dumps(asdict(outcome) | {"argv": case.argv, "expect": case.expect,
                                                                  "outputs": case.outputs}, indent=1) + "\n")
    command = shlex.join([sys.executable, *SCRIPT[case.target], *case.argv])
    (where / "cmd.sh").write_text(f"""#!/bin/sh
# Fuzz case {case.id} ({case.family}, {case.target}, {'subprocess' if case.subprocess else 'in-process'}):
#   {'; '.join(case.what)[:300]}
# Violations: {'; '.join(v['kind'] + ': ' + v['detail'] for v in outcome.violations)[:300]}
# Sentinels the fuzzer put in output files: {', '.join(o for o in case.outputs if o not in case.files) or 'none'}.
# Runs in a copy of run/, so the saved inputs stay as they were. Rerun in the fuzzer:
#   {REPO}/misc/fuzz/run.py --case {case.id}
set -e
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
cp -a "$here/run/." "$work/"
cd "$work"
echo "running in $work" >&2
XDG_CACHE_HOME="$work/.cache" exec {command}
""")
    os.chmod(where / "cmd.sh", 0o755)
    return where


@dataclass
class Summary:
    seed: int | None
    cases: int = 0
    seconds: float = 0.0
    by_family: Counter = field(default_factory=Counter)
    by_target: Counter = field(default_factory=Counter)
    subprocess_cases: int = 0
    exit_codes: Counter = field(default_factory=Counter)
    violations: Counter = field(default_factory=Counter)  # kind -> cases
    claims: int = 0
    confirmed: int = 0
    unverified: int = 0
    records: list[dict] = field(default_factory=list)  # one per violating case

    def add(self, outcome: Outcome) -> None:
        self.cases += 1
        self.seconds += outcome.seconds
        self.by_family[outcome.family] += 1
        self.by_target[outcome.target] += 1
        self.subprocess_cases += outcome.subprocess
        self.exit_codes["timeout" if outcome.code is None else str(outcome.code)] += 1
        for kind in {v["kind"] for v in outcome.violations}:
            self.violations[kind] += 1
        self.claims += outcome.claims
        self.confirmed += outcome.confirmed
        self.unverified += outcome.unverified
        if outcome.violations:
            self.records.append(asdict(outcome))

    def as_json(self) -> dict:
        return {"seed": self.seed, "cases": self.cases, "seconds": round(self.seconds, 1),
                "by_family": dict(self.by_family), "by_target": dict(self.by_target),
                "subprocess_cases": self.subprocess_cases,
                "exit_codes": dict(sorted(self.exit_codes.items(), key=lambda kv: _code_order(kv[0]))),
                "violating_cases": len(self.records),
                "violations": {kind: self.violations.get(kind, 0) for kind in invariants.KINDS},
                "unsolvable_claims": {"checked": self.claims, "confirmed": self.confirmed,
                                      "unverified": self.unverified},
                "records": self.records}


def _code_order(text: str) -> tuple[int, int]:
    return (1, 0) if not text.lstrip("-").isdigit() else (0, int(text))


def _signature(record: dict, violation: dict) -> str:
    """Violations alike up to numbers and quoted values, for grouping in the Markdown summary."""
    detail = re.sub(r"'[^']*'|\"[^\"]*\"", "'…'", violation["detail"])
    detail = re.sub(r"\d{3,}|line \d+|position \d+", "N", detail)[:120]
    return f"{violation['kind']} | {record['target']} | {record['family']} | {detail}"


def markdown(summary: Summary) -> str:
    data = summary.as_json()
    lines = [f"# Fuzz run (seed {summary.seed})", "",
             f"{summary.cases} cases in {summary.seconds:.0f} s of case time; {summary.subprocess_cases} as "
             f"subprocesses; {len(summary.records)} cases with violations.", "",
             "| family | cases |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in sorted(summary.by_family.items())]
    lines += ["", "| exit code | cases |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in data["exit_codes"].items()]
    lines += ["", "| violation | cases |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in data["violations"].items()]
    claims = data["unsolvable_claims"]
    lines += ["", f"Unsolvability claims checked by blind search: {claims['checked']} "
              f"({claims['confirmed']} confirmed, {claims['unverified']} without an answer).", ""]
    groups: dict[str, list[dict]] = {}
    for record in summary.records:
        for violation in record["violations"]:
            groups.setdefault(_signature(record, violation), []).append(record)
    if groups:
        lines += ["## Violations, grouped", "", "| kind, target, family, detail | cases | examples (repro/ID) |",
                  "|---|---|---|"]
        for signature, records in sorted(groups.items(), key=lambda kv: (-len(kv[1]), kv[0])):
            examples = ", ".join(f"`{r['id']}`" for r in records[:3])
            lines.append(f"| {signature.replace('|', '/')} | {len(records)} | {examples} |")
        lines += ["", "## Every violating case", ""]
        for record in summary.records:
            kinds = ", ".join(sorted({v["kind"] for v in record["violations"]}))
            lines.append(f"- `{record['id']}` {kinds} ({record['target']}, exit {record['code']}): "
                         f"{'; '.join(record['what'])[:200]}")
    return "\n".join(lines) + "\n"


def write_summary(summary: Summary, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / "summary.json").write_text(json.dumps(summary.as_json(), indent=1) + "\n")
    (out / "summary.md").write_text(markdown(summary))


def run(ids: list[str], out: Path | None, seed: int | None = None, progress: bool = False,
        save_all: bool = False, every: int = 250) -> Summary:
    """Run the cases with these ids; with `out`, reproducers and summaries go there."""
    execute.preload()
    summary = Summary(seed)
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="fuzz-work-") as tmp:
        for n, case_id in enumerate(ids, 1):
            case = make_case(case_id)
            outcome, result = run_case(case, Path(tmp))
            summary.add(outcome)
            if out is not None and (outcome.violations or save_all):
                save_reproducer(case, outcome, result, out)
            if progress and (n % 50 == 0 or n == len(ids)):
                print(f"{n}/{len(ids)} cases, {len(summary.records)} violating, "
                      f"{time.monotonic() - started:.0f} s", file=sys.stderr, flush=True)
            if out is not None and n % every == 0:
                write_summary(summary, out)
    if out is not None:
        write_summary(summary, out)
    return summary
