"""What every run must satisfy, whatever its input: the checks behind each violation kind.

exit-code        the code is one the README documents for that command
traceback        no Python traceback on stdout or stderr
error-lines      an error is exactly one line on stderr (FD's own log lines and search output aside)
clobbered        a failed run left every output file as it was, or removed it
partial-file     no temporary file of an atomic write is left behind
malformed-output an output that was written parses (JSON, the report's schema, SAS, CSV, PNG, plan)
false-unsolvable a run that says "unsolvable" is right: blind search on the attacked task finds no plan
accepted-invalid a planted invalid input was run anyway (exit 0, or the search started)
wrong-code       a planted invalid input was refused, but with another code than documented
hang             the run did not end within the case's time limit
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from adversarial_translate.errors import code, returncodes

from .cases import REPO, Case
from .execute import Result

KINDS = ("exit-code", "traceback", "error-lines", "clobbered", "partial-file", "malformed-output",
         "false-unsolvable", "accepted-invalid", "wrong-code", "hang")
TRACEBACK = "Traceback (most recent call last)"
# FD's own log lines on stderr: its driver's logging format, and its PDDL parser's warnings
# (fast_downward.translate.pddl_parser.warning; one of them goes on for a second line).
FD_LOG = re.compile(r"^((INFO|WARNING|ERROR|CRITICAL|DEBUG) {2,}|Warning: |Interpreting as predicate in conditions\.$)")
# FD's driver names an empty limit so: its own message, which our driver passes on unchanged.
FD_EMPTY_VALUE = re.compile(r"malformed (time|memory) limit parameter: $")
TEMPORARY = re.compile(r"^\..+\.tmp$")  # adversarial_translate.files.write_atomically's names
SENTINEL = "fuzz sentinel {id} {path}\n"


@lru_cache(maxsize=1)
def fd_codes() -> frozenset[int]:
    """FD's documented exit codes: all of returncodes but 'plan found and out of memory/time'."""
    names = [n for n in vars(returncodes()) if n.isupper() and not n.startswith("SEARCH_PLAN_FOUND")]
    return frozenset(int(getattr(returncodes(), n)) for n in names)


def allowed(target: str) -> frozenset[int]:
    own = {"build-window-table": ("SUCCESS", "TRANSLATE_INPUT_ERROR", "DRIVER_INPUT_ERROR"),
           "robustness-curve": ("SUCCESS", "TRANSLATE_INPUT_ERROR", "DRIVER_INPUT_ERROR", "SEARCH_UNSUPPORTED"),
           "make-robustness-suite": ("SUCCESS", "TRANSLATE_INPUT_ERROR", "DRIVER_INPUT_ERROR", "DRIVER_CRITICAL_ERROR"),
           "maze-attack": ("SUCCESS", "TRANSLATE_INPUT_ERROR", "DRIVER_INPUT_ERROR")}
    if target in own:
        return frozenset(code(n) for n in own[target])
    return fd_codes()


@dataclass
class Violation:
    kind: str
    detail: str


@dataclass
class Verdict:
    violations: list[Violation] = field(default_factory=list)
    claims: int = 0  # unsolvability claims checked
    confirmed: int = 0
    unverified: int = 0

    def add(self, kind: str, detail: str) -> None:
        self.violations.append(Violation(kind, detail))


def search_ran(case: Case, result: Result) -> bool:
    """The driver got to its search step, so the translate step's outputs were due."""
    return case.target == "driver" and ("Running search" in result.stdout or "search exit code:" in result.stdout)


def failed(case: Case, result: Result) -> bool:
    """The run ended before any output was due: outputs must be as before."""
    return result.code != 0 and not search_ran(case, result)


def is_error(case: Case, result: Result) -> bool:
    """An exit that must come with one line on stderr saying why."""
    if result.code in (None, 0) or search_ran(case, result):
        return False
    if case.target in ("driver", "translator"):
        return result.code >= 30 or result.code not in fd_codes()
    return True


def error_lines(result: Result) -> list[str]:
    return [line for line in result.stderr.splitlines() if line.strip() and not FD_LOG.match(line)]


def snapshot(run_dir: Path, outputs: dict[str, str]) -> dict[str, bytes | None]:
    found: dict[str, bytes | None] = {}
    for path in outputs:
        target = run_dir / path
        found[path] = target.read_bytes() if target.is_file() else None
    return found


def check(case: Case, result: Result, run_dir: Path, before: dict[str, bytes | None]) -> Verdict:
    verdict = Verdict()
    if result.code is None:
        verdict.add("hang", f"no exit within {case.timeout:g} s")
        return verdict
    if result.code not in allowed(case.target):
        verdict.add("exit-code", f"exit {result.code} not in {sorted(allowed(case.target))}")
    for stream, text in (("stdout", result.stdout), ("stderr", result.stderr)):
        if TRACEBACK in text:
            last = [line for line in text.splitlines() if line.strip()][-1:]
            verdict.add("traceback", f"on {stream}: {last[0][:200] if last else ''}")
    if is_error(case, result):
        lines = error_lines(result)
        if len(lines) != 1:
            verdict.add("error-lines", f"{len(lines)} lines on stderr: " + " | ".join(l[:120] for l in lines[:4]))
        elif (len(lines[0].strip()) < 12 or lines[0].rstrip().endswith(":")) and not FD_EMPTY_VALUE.search(lines[0]):
            verdict.add("error-lines", f"unclear: {lines[0]!r}")
    _check_files(case, result, run_dir, before, verdict)
    if case.expect is not None and result.code != case.expect:
        kind = "accepted-invalid" if result.code == 0 or search_ran(case, result) else "wrong-code"
        planted = [w for w in case.what if "invalid" in w or "not one of" in w or w.startswith(("--", "m.", "t.json"))]
        verdict.add(kind, f"expected exit {case.expect}, got {result.code}: {'; '.join(planted or case.what)[:200]}")
    _check_claims(case, result, run_dir, verdict)
    return verdict


def _check_files(case: Case, result: Result, run_dir: Path, before: dict[str, bytes | None], verdict: Verdict) -> None:
    after = snapshot(run_dir, case.outputs)
    for path, kind in case.outputs.items():
        old, new = before.get(path), after[path]
        if new is None or new == old:
            continue
        if failed(case, result):
            verdict.add("clobbered", f"{path} changed ({len(new)} bytes) by a run that failed with {result.code}")
        problem = malformed(kind, new)
        if problem:
            verdict.add("malformed-output", f"{path}: {problem}")
    for path in run_dir.rglob("*"):
        if TEMPORARY.match(path.name):
            verdict.add("partial-file", f"left behind: {path.relative_to(run_dir)}")


@lru_cache(maxsize=1)
def _report_validator():
    from jsonschema import Draft202012Validator

    from adversarial_translate.adversary.core.attack_report import load_schema
    return Draft202012Validator(load_schema())


def malformed(kind: str, data: bytes) -> str | None:
    """Why an output of this kind is not well formed (None: it is)."""
    try:
        text = data.decode()
    except UnicodeDecodeError:
        return None if kind == "png" else "not UTF-8"
    if kind in ("json", "report", "curve"):
        try:
            value = json.loads(text)
        except ValueError as error:
            return f"not JSON ({error})"
        if kind == "report":
            errors = sorted(_report_validator().iter_errors(value), key=str)
            return f"report schema: {errors[0].message[:150]}" if errors else None
        if kind == "curve" and not (isinstance(value, dict) and isinstance(value.get("rows"), list)):
            return "no rows"
        return None
    if kind == "sas":
        return _sas_problem(text)
    if kind == "pddl":
        from adversarial_translate.export import pddl_text
        try:
            pddl_text.parse(text)
        except ValueError as error:
            return f"not PDDL ({error})"
        return None
    if kind == "csv":
        rows = list(csv.reader(io.StringIO(text)))
        return None if rows and len(rows[0]) > 1 else "no CSV header"
    if kind == "png":
        return None if data.startswith(b"\x89PNG") else "not a PNG"
    if kind == "plan":
        lines = [l for l in text.splitlines() if l.strip()]
        ok = lines and all(l.startswith("(") and l.endswith(")") for l in lines[:-1]) and lines[-1].startswith("; cost")
        return None if ok else "not an FD plan"
    return None


def _sas_problem(text: str) -> str | None:
    """A light reading of FD's SAS format: sections and their counts agree."""
    lines = text.splitlines()
    if not lines or lines[0] != "begin_version":
        return "does not start with begin_version"
    try:
        at = lines.index("end_goal")
        operators = int(lines[at + 1])
    except (ValueError, IndexError):
        return "no goal section or operator count"
    if lines.count("begin_operator") != operators or lines.count("end_operator") != operators:
        return f"{operators} operators announced, {lines.count('begin_operator')} written"
    last = max((i for i, line in enumerate(lines) if line == "end_operator"), default=at + 1)
    try:
        rules = int(lines[last + 1])
    except (ValueError, IndexError):
        return "no axiom count"
    if lines.count("begin_rule") != rules:
        return f"{rules} axioms announced, {lines.count('begin_rule')} written"
    return None


def _claims(case: Case, result: Result, run_dir: Path) -> list[str]:
    """Why this run says the attacked task is unsolvable (empty: it does not)."""
    found = []
    # FD's 12 (SEARCH_UNSOLVED_INCOMPLETE) says no plan was found, not that none exists: an incomplete search,
    # or an online agent stopped by its step limit (seed 29, case 231: steps=3 against a 6-step plan)
    unsolvable = {code(n) for n in ("TRANSLATE_UNSOLVABLE", "SEARCH_UNSOLVABLE")}
    if case.target == "driver" and "--adversary" in case.argv and result.code in unsolvable \
            and search_ran(case, result):
        found.append(f"exit {result.code}")
    for path, kind in case.outputs.items():
        if kind != "report" or not (run_dir / path).is_file() or (result.code != 0 and not search_ran(case, result)):
            continue
        try:
            report = json.loads((run_dir / path).read_text())
        except ValueError:
            continue
        for key in ("attacked_unsolvable", "unsolvable"):
            if isinstance(report, dict) and report.get(key) is True:
                found.append(f'report "{key}": true')
    return found


_VERIFIED: dict[str, bool | None] = {}


def plan_exists(sas: bytes, limit: float = 20.0) -> bool | None:
    """Blind search with FD's own driver: True (a plan), False (proved none), None (no answer)."""
    digest = hashlib.sha256(sas).hexdigest()
    if digest not in _VERIFIED:
        with tempfile.TemporaryDirectory(prefix="fuzz-verify-") as tmp:
            (Path(tmp) / "task.sas").write_bytes(sas)
            try:
                status = subprocess.run([sys.executable, str(REPO / "fast-downward.py"), "--search-time-limit",
                                         f"{limit:g}s", "task.sas", "--search", "astar(blind())"], cwd=tmp,
                                        capture_output=True, timeout=limit + 20).returncode
            except subprocess.TimeoutExpired:
                status = -1
        _VERIFIED[digest] = True if status == 0 else False if status in (code("SEARCH_UNSOLVABLE"),
                                                                          code("TRANSLATE_UNSOLVABLE")) else None
    return _VERIFIED[digest]


def _check_claims(case: Case, result: Result, run_dir: Path, verdict: Verdict) -> None:
    if not case.claims_checked:
        return
    claims = _claims(case, result, run_dir)
    sas = run_dir / "output.sas"
    if claims:
        verdict.claims += 1
        if not sas.is_file() or _sas_problem(sas.read_text(errors="replace")) or sas.stat().st_size > 500_000:
            verdict.unverified += 1
        else:
            answer = plan_exists(sas.read_bytes())
            if answer is True:
                verdict.add("false-unsolvable", f"{', '.join(claims)}, but blind search finds a plan for output.sas")
            elif answer is False:
                verdict.confirmed += 1
            else:
                verdict.unverified += 1
    _check_curve(case, result, run_dir, verdict)


def _check_curve(case: Case, result: Result, run_dir: Path, verdict: Verdict) -> None:
    """robustness-curve rows that say unsolvable: remove their operators and search blind."""
    paths = [p for p, kind in case.outputs.items() if kind == "curve" and (run_dir / p).is_file()]
    if case.target != "robustness-curve" or result.code != 0 or not paths or case.pddl is None:
        return
    try:
        rows = json.loads((run_dir / paths[0]).read_text()).get("rows", [])
    except (ValueError, AttributeError):
        return
    for row in [r for r in rows if isinstance(r, dict) and r.get("unsolvable") is True][:2]:
        verdict.claims += 1
        removed = row.get("removed") or []
        with tempfile.TemporaryDirectory(prefix="fuzz-curve-") as tmp:
            domain, problem = (str(run_dir / p) for p in case.pddl)
            spec = f"k={len(removed)},method=list,ops={''.join(removed)}" if removed else "k=0,method=random"
            subprocess.run([sys.executable, str(REPO / "fast-downward.py"), "--translate", "--adversary", spec,
                            domain, problem], cwd=tmp, capture_output=True, timeout=60)
            sas = Path(tmp) / "output.sas"
            answer = plan_exists(sas.read_bytes()) if sas.is_file() else None
        if answer is True:
            verdict.add("false-unsolvable", f"curve row k={row.get('k')} (proved: {row.get('proved')}) removes "
                                            f"{removed}: blind search finds a plan")
        elif answer is False:
            verdict.confirmed += 1
        else:
            verdict.unverified += 1
