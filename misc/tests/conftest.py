"""Shared fixtures: the repository, the bundled examples, running our fast-downward.py, and the
check that every attack report the suite produces matches the shipped JSON Schema.

Reports come from three places, each checked here or through a helper defined here: driver runs
through the `fast_downward` fixture (`ReportWatch`), driver runs of the experiment tests
(`ReportWatch`, `check_reports_under`), and in-process method runs (`check_report`, in test_exact).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any, Sequence

import pytest
from jsonschema import Draft202012Validator

from adversarial_driver.arguments import split_adversary_args
from adversarial_driver.translate_step import report_path
from adversarial_translate.adversary.core.attack_report import load_schema
from adversarial_translate.errors import UsageError
from adversarial_translate.benchmarks import benchmarks_root  # noqa: F401 (tests import it from here)

REPO = Path(__file__).resolve().parents[2]
AIR_CARGO = REPO / "examples" / "air-cargo"
DOMAIN = AIR_CARGO / "domain.pddl"

REPORT_VALIDATOR = Draft202012Validator(load_schema())
# What was validated, for the summary line: report files by (path, inode, mtime), so a file read
# twice counts once, and the number of in-memory reports.
_VALIDATED_FILES: set[tuple[str, int, int]] = set()
_VALIDATED_IN_MEMORY = [0]


def check_report(report: dict[str, Any]) -> dict[str, Any]:
    """Raise jsonschema.ValidationError unless `report` matches report.schema.json; returns it."""
    REPORT_VALIDATOR.validate(report)
    _VALIDATED_IN_MEMORY[0] += 1
    return report


def _stamp(path: Path) -> tuple[int, int] | None:
    """Identifies one write of `path`: the report is replaced atomically, so a new file each time."""
    try:
        status = path.stat()
    except (FileNotFoundError, NotADirectoryError):
        return None
    return status.st_ino, status.st_mtime_ns


def check_report_file(path: Path) -> dict[str, Any]:
    """Read a report file and validate it (counted once per written file)."""
    path = Path(path)
    report = json.loads(path.read_text())
    REPORT_VALIDATOR.validate(report)
    stamp = _stamp(path)
    if stamp is not None:
        _VALIDATED_FILES.add((str(path.resolve()), *stamp))
    return report


def check_reports_under(root: Path) -> list[dict[str, Any]]:
    """Validate every adversary.json below `root` (the run directories of a lab experiment)."""
    return [check_report_file(path) for path in sorted(Path(root).rglob("adversary.json"))]


def _plan_file(fd_args: Sequence[str]) -> str:
    """FD's --plan-file (default sas_plan), which the report's default location follows."""
    plan = "sas_plan"
    for position, arg in enumerate(fd_args):
        if arg == "--plan-file" and position + 1 < len(fd_args):
            plan = fd_args[position + 1]
        elif arg.startswith("--plan-file="):
            plan = arg.partition("=")[2]
    return plan


class ReportWatch:
    """Around one driver run: where the driver writes its report (by the driver's own rules), and
    after the run, validation of that report if the run wrote it."""

    # Exit codes after which the translate step ran to its end, so a report must exist.
    WRITES_REPORT = (0, 11)

    def __init__(self, args: Sequence[object], cwd: Path) -> None:
        self.path: Path | None = None
        self.before: tuple[int, int] | None = None
        try:
            fd_args, options = split_adversary_args([str(arg) for arg in args])
        except UsageError:
            return  # the driver refuses these arguments before any report is written
        if options is not None:
            self.path = Path(cwd) / report_path(options, Path(_plan_file(fd_args)))
            self.before = _stamp(self.path)

    def check(self, returncode: int) -> dict[str, Any] | None:
        """The validated report this run wrote; None when it wrote none (and was not expected to)."""
        if self.path is None:
            return None
        written = self.path.exists() and _stamp(self.path) != self.before
        if not written:
            assert returncode not in self.WRITES_REPORT, f"exit code {returncode} but no report at {self.path}"
            return None
        return check_report_file(self.path)


def pytest_terminal_summary(terminalreporter) -> None:
    files, in_memory = len(_VALIDATED_FILES), _VALIDATED_IN_MEMORY[0]
    if files or in_memory:
        terminalreporter.write_line(f"adversary reports validated against report.schema.json: {files + in_memory} "
                                    f"({files} files written by the driver, {in_memory} built in memory)")


class Run:
    def __init__(self, completed: subprocess.CompletedProcess, cwd: Path) -> None:
        self.returncode = completed.returncode
        self.stdout = completed.stdout
        self.stderr = completed.stderr
        self.cwd = cwd

    def report(self, name: str = "adversary.json") -> dict:
        return check_report_file(self.cwd / name)

    def plan(self, name: str = "sas_plan") -> list[str]:
        return [line for line in (self.cwd / name).read_text().splitlines() if line.startswith("(")]

    def cost(self, name: str = "sas_plan") -> int:
        last = (self.cwd / name).read_text().strip().splitlines()[-1]
        return int(last.split("=")[1].split()[0])


@pytest.fixture
def fast_downward(tmp_path):
    """Run ./fast-downward.py (ours, or FD's own with `fd=True`) in a temporary directory."""
    def run(*args: str, fd: bool = False, timeout: float = 300) -> Run:
        if fd:
            from adversarial_translate import fd_install
            script = fd_install.downward_root() / "fast-downward.py"
        else:
            script = REPO / "fast-downward.py"
        watch = ReportWatch(args, tmp_path)
        completed = subprocess.run([sys.executable, str(script), *map(str, args)], cwd=tmp_path,
                                   capture_output=True, text=True, timeout=timeout)
        watch.check(completed.returncode)
        return Run(completed, tmp_path)
    return run


@pytest.fixture(scope="session")
def translated():
    """Translate an air-cargo problem once per session to a SASTask (the translator API)."""
    cache: dict[str, object] = {}

    def get(problem: str = "p02.pddl"):
        if problem not in cache:
            cache[problem] = translate(DOMAIN, AIR_CARGO / problem)
        return cache[problem]
    return get


def translate(domain: Path, problem: Path):
    """The SAS task of a problem, translated quietly with our one translate function."""
    from adversarial_translate.translation import translate as translate_task

    return translate_task(domain, problem)
