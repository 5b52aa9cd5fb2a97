"""Shared fixtures: the repository, the bundled examples, and running our fast-downward.py."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from adversarial_translate.benchmarks import benchmarks_root  # noqa: F401 (tests import it from here)

REPO = Path(__file__).resolve().parents[2]
AIR_CARGO = REPO / "examples" / "air-cargo"
DOMAIN = AIR_CARGO / "domain.pddl"


class Run:
    def __init__(self, completed: subprocess.CompletedProcess, cwd: Path) -> None:
        self.returncode = completed.returncode
        self.stdout = completed.stdout
        self.stderr = completed.stderr
        self.cwd = cwd

    def report(self, name: str = "adversary.json") -> dict:
        return json.loads((self.cwd / name).read_text())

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
        completed = subprocess.run([sys.executable, str(script), *map(str, args)], cwd=tmp_path,
                                   capture_output=True, text=True, timeout=timeout)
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
    import contextlib
    import io

    from fast_downward.translate import normalize, options, pddl_parser
    from fast_downward.translate.main import pddl_to_sas

    options.set_options([str(domain), str(problem)])
    with contextlib.redirect_stdout(io.StringIO()):
        task = pddl_parser.open(domain_filename=str(domain), problem_filename=str(problem))
        normalize.normalize(task)
        return pddl_to_sas(task)
