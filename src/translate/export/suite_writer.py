"""Robustness suites: every task of downward-benchmarks suites, attacked at each budget, written as PDDL.

`OUT/<suite>-k<K>/` mirrors the suite folder (the same domain and problem file names, so lab's suites
and DOWNWARD_BENCHMARKS work unchanged) and holds `manifest.json`: per task, what was removed, by which
method and seed, whether unsolvability is certified and the attacked optimum where an exact method
proved it. Each task is translated once and attacked at every budget from a copy in memory. Every
schema is guarded (`guard=all`), so the tasks of a suite share one domain file, as in the source.

A task's result per budget is also kept as `.manifest/<problem>.json`, written last: a rerun skips
tasks whose fragments are there (resuming), and concurrent writers (local jobs, Slurm tasks) never
write the same file; `manifest.json` is the merge of the fragments.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..benchmarks import domain_file
from ..errors import AdversaryError, OutputError
from ..files import write_atomically
from .attacked_pddl import attacked_pddl, attacked_task

FRAGMENTS = ".manifest"
MANIFEST = "manifest.json"


@dataclass(frozen=True)
class SuiteTask:
    """One task of a suite, to be attacked at every budget."""

    suite: Path
    problem: Path
    budgets: tuple[int, ...]
    keys: str  # the SPEC without k (method, seed, threat-model keys)
    out: Path
    time_limit: float | None = None

    @property
    def domain(self) -> Path:
        return domain_file(self.problem)

    def spec(self, k: int) -> str:
        return ",".join(filter(None, [f"k={k}", self.keys]))

    def folder(self, k: int) -> Path:
        return attacked_folder(self.out, self.suite, k)

    def fragment(self, k: int) -> Path:
        return self.folder(k) / FRAGMENTS / f"{self.problem.name}.json"

    def done(self) -> bool:
        return all(self.fragment(k).is_file() for k in self.budgets)


def attacked_folder(out: Path, suite: Path, k: int) -> Path:
    return out / f"{suite.name}-k{k}"


def manifest_entry(report: dict[str, Any]) -> dict[str, Any]:
    """The manifest's figures of one attack, from its report."""
    unsolvable = report.get("attacked_unsolvable")
    return {"status": "done", "method": report["method"], "seed": report["seed"], "spec": report["spec"],
            "removed": report["removed"], "units": report.get("units"),
            "removed_facts": [f for unit in report.get("units") or [] for f in unit.get("facts", [])],
            "budget_used": report.get("budget_used", len(report["removed"])),
            "attacked_unsolvable": unsolvable,
            "certified_unsolvable": bool(unsolvable and (report.get("certificate") or report.get("proved"))),
            "attacked_optimum": report.get("optimum") if report.get("proved") else None,
            "witness_cost": report.get("witness_cost"),  # keep=solvable: a plan of the attacked task
            "base_cost": report["base_cost"], "timed_out": report["timed_out"],
            "adversary_time_s": report["adversary_time_s"]}


def _write_domain(path: Path, text: str) -> None:
    """The attacked domain file. A shared `domain.pddl` is written by every task of the suite, and all
    must give the same text (guard=all sees to it): once a task of the folder is finished, a different
    text is an error; before that, whatever is there is replaced. A per-instance domain has one task."""
    if path.name == "domain.pddl" and path.is_file() and any((path.parent / FRAGMENTS).glob("*.json")):
        if path.read_text(errors="replace") == text:
            return
        raise OutputError(f"{path}: another task of the suite gave a different attacked domain")
    write_atomically(path, text)


def attack_task(task: SuiteTask) -> list[dict[str, Any]]:
    """Attack one task at every budget, write its files and fragments; the entries, one per budget.
    Runs in a worker process: every error becomes an entry, never an exception."""
    from ..adversary import attack
    from ..adversary.core.budget import Budget
    from ..adversary.core.domain import domain_info
    from ..translation import translate

    entries: list[dict[str, Any]] = []
    try:
        domain = task.domain
        sas_task = translate(domain, task.problem)
        texts = (domain.read_text(encoding="utf-8", errors="replace"),
                 task.problem.read_text(encoding="utf-8", errors="replace"))
        info = domain_info(domain)
    except (AdversaryError, OSError) as error:
        return [_record(task, k, _error_entry(task, k, error)) for k in task.budgets]
    for k in task.budgets:
        try:
            attacked = copy.deepcopy(sas_task)
            spec = attack.parse(task.spec(k))
            report = attack.attack(attacked, spec, Budget(task.time_limit), log=lambda line: None, domain=info,
                                   pddl=(domain, task.problem))
            kept = [op.name for op in attacked.operators]
            domain_text, problem_text = attacked_pddl(*texts, attacked_task(report, kept), spec.get("pddl"),
                                                      guard="all")
            folder = task.folder(k)
            folder.mkdir(parents=True, exist_ok=True)
            _write_domain(folder / domain.name, domain_text)
            write_atomically(folder / task.problem.name, problem_text)
            entry = manifest_entry(report)
        except (AdversaryError, OSError) as error:
            entry = _error_entry(task, k, error)
        entries.append(_record(task, k, entry))
    return entries


def _error_entry(task: SuiteTask, k: int, error: BaseException) -> dict[str, Any]:
    return {"status": "error", "spec": task.spec(k), "error": " ".join(str(error).split()) or type(error).__name__}


def _record(task: SuiteTask, k: int, entry: dict[str, Any]) -> dict[str, Any]:
    """Write the task's fragment for budget k (after its PDDL files: a fragment means the files are whole)."""
    entry = {"problem": task.problem.name, "k": k, **entry}
    fragment = task.fragment(k)
    fragment.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(fragment, json.dumps(entry, indent=1) + "\n")
    return entry


def write_manifest(folder: Path, suite: Path, k: int, keys: str) -> dict[str, Any]:
    """manifest.json of one attacked suite folder: the merge of its fragments."""
    tasks = {}
    for fragment in sorted((folder / FRAGMENTS).glob("*.json")):
        entry = json.loads(fragment.read_text())
        tasks[entry.pop("problem")] = entry
    manifest = {"source": str(suite), "suite": suite.name, "k": k, "keys": keys,
                "tasks": tasks, "done": sum(e["status"] == "done" for e in tasks.values()),
                "errors": sum(e["status"] == "error" for e in tasks.values())}
    write_atomically(folder / MANIFEST, json.dumps(manifest, indent=1) + "\n")
    return manifest
