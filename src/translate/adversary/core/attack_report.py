"""The attack report (JSON, written atomically) and the log lines lab parsers read."""

from __future__ import annotations

import json
import resource
from importlib import resources
from pathlib import Path
from typing import Any

from ... import fd_install, version
from ...files import write_atomically
from .method import AttackResult
from .spec import AdversarySpec

LOG_PREFIX = "Adversary"
# Raised when a key changes meaning or goes away; new keys keep the version (the schema allows them).
SCHEMA_VERSION = 1
SCHEMA_FILE = "report.schema.json"


def peak_memory_kb() -> dict[str, int]:
    return {"self": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
            "children": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss}


def build_report(spec: AdversarySpec, result: AttackResult, operators_before: int,
                 operators_after: int, seconds: float, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    memory = peak_memory_kb()
    report: dict[str, Any] = {
        "schema_version": SCHEMA_VERSION,
        "spec": spec.text, "method": spec.method, "k": spec.k, "seed": spec.seed,
        "removed": [removal.name for removal in result.removals],
        "removals": [removal.as_json() for removal in result.removals],
        "operators_before": operators_before, "operators_after": operators_after,
        "base_cost": result.base_cost,
        "attacked_unsolvable": result.attacked_unsolvable,
        "timed_out": result.timed_out,
        "adversary_time_s": round(seconds, 4),
        "adversary_peak_memory_kb": memory["self"],
        "adversary_children_peak_memory_kb": memory["children"],
        "notes": result.notes,
        "fd_version": fd_install.fd_version(),
        "version": version(),
    }
    report.update(result.extra)
    report.update(extra or {})
    return report


def load_schema() -> dict[str, Any]:
    """The report's JSON Schema (draft 2020-12), shipped as package data so readers can validate reports."""
    text = resources.files(__package__).joinpath(SCHEMA_FILE).read_text(encoding="utf-8")
    return json.loads(text)


def report_text(report: dict[str, Any]) -> str:
    """The report file's text (for callers that write it together with other outputs)."""
    return json.dumps(report, indent=2, allow_nan=False) + "\n"


def write_report(path: Path, report: dict[str, Any]) -> None:
    write_atomically(Path(path), report_text(report))


def log_lines(report: dict[str, Any]) -> list[str]:
    """One line per removed operator plus a summary, in a form lab's regex parsers can read."""
    lines = [f"{LOG_PREFIX} method: {report['method']}", f"{LOG_PREFIX} k: {report['k']}"]
    for position, name in enumerate(report["removed"], 1):
        lines.append(f"{LOG_PREFIX} removed operator {position}: {name}")
    facts = [fact for unit in report.get("units", []) for fact in unit.get("facts", [])]
    lines += [f"{LOG_PREFIX} removed fact {position}: {fact}" for position, fact in enumerate(facts, 1)]
    lines += [f"{LOG_PREFIX} removed operators: {len(report['removed'])}",
              f"{LOG_PREFIX} operators: {report['operators_before']} -> {report['operators_after']}",
              f"{LOG_PREFIX} attacked task unsolvable: {report['attacked_unsolvable']}",
              f"{LOG_PREFIX} timed out: {report['timed_out']}",
              f"{LOG_PREFIX} time: {report['adversary_time_s']:.3f}s"]
    lines += [f"{LOG_PREFIX} note: {note}" for note in report["notes"]]
    return lines
