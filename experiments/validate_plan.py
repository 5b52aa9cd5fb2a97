"""Validate a run's plan against the original PDDL task (unified-planning) and check it avoids removed operators.

Used as the ``validate`` command of every run (after ``planner``), in the run directory:

    python validate_plan.py DOMAIN PROBLEM [--plan sas_plan] [--report adversary.json] [--out validation.json]

Writes ``validation.json``: ``status`` (valid, invalid, no-plan, error), ``reason``, ``cost`` (the validator's
plan cost: action costs, or plan length for unit-cost tasks), ``plan_length``, ``uses_removed`` (plan steps the
adversary had removed; online, steps after the removal). Never writes to stderr (lab counts that as an error); always exits 0.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import types
import warnings
from pathlib import Path


def plan_steps(path: Path) -> list[str]:
    """The steps of a plan file, normalised to "(name arg ...)" in lower case."""
    steps = []
    for line in path.read_text().splitlines():
        line = line.split(";", 1)[0].strip()
        if line.startswith("("):
            steps.append("(" + " ".join(line.strip("()").lower().split()) + ")")
    return steps


def find_plan(run_dir: Path, name: str = "sas_plan") -> Path | None:
    """sas_plan, or the last of sas_plan.1, sas_plan.2, ... (anytime configurations)."""
    plain = run_dir / name
    if plain.is_file():
        return plain
    numbered = [p for p in run_dir.glob(name + ".*") if p.suffix[1:].isdigit()]
    return max(numbered, key=lambda p: int(p.suffix[1:])) if numbered else None


def _normal(name: str) -> str:
    return "(" + " ".join(name.strip("()").lower().split()) + ")"


def removed_operators(report: Path) -> dict[str, int]:
    """The adversary's removed operators, normalised like plan steps, each with the first plan step it
    is gone for: 0 offline, the step of its removal online (none without a report)."""
    if not report.is_file():
        return {}
    data = json.loads(report.read_text())
    if data.get("mode") == "online":
        gone: dict[str, int] = {}
        for intervention in data.get("online", {}).get("interventions", []):
            for name in intervention.get("operators", []):
                gone.setdefault(_normal(name), intervention["step"])
        return gone
    return {_normal(name): 0 for name in data.get("removed", [])}


def _prepare(problem):
    """FD's conventions UP lacks: total-cost starts at 0; other undefined numbers get a poison value."""
    em = problem.environment.expression_manager
    for fluent in problem.fluents:
        numeric = fluent.type.is_int_type() or fluent.type.is_real_type()
        if numeric and fluent not in problem.fluents_defaults:
            # An action whose cost FD could not instantiate would show up as a huge cost (cost mismatch).
            problem.fluents_defaults[fluent] = em.Int(0 if fluent.name == "total-cost" else 10**9)


def up_validate(domain: Path, problem_file: Path, plan: Path) -> tuple[str, str, float | None]:
    """(status, reason, cost) from unified-planning's sequential plan validator."""
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import PlanValidator, get_environment

    env = get_environment()
    env.credits_stream = None
    env.error_used_name = False  # floortile names an action and a predicate "up"
    reader = PDDLReader(env)
    problem = reader.parse_problem(str(domain), str(problem_file))
    _prepare(problem)
    up_plan = reader.parse_plan(problem, str(plan))
    with PlanValidator(problem_kind=problem.kind) as validator:
        result = validator.validate(problem, up_plan)
    status = "valid" if result.status.name == "VALID" else "invalid"
    values = list((result.metric_evaluations or {}).values())
    cost = float(str(values[0])) if values else float(len(up_plan.actions))
    return status, str(result.reason or ""), cost


def validate(domain: Path, problem: Path, run_dir: Path, plan_name: str = "sas_plan",
             report_name: str = "adversary.json") -> dict:
    """The validation record of one run directory."""
    plan = find_plan(run_dir, plan_name)
    if plan is None:
        return {"status": "no-plan", "reason": "", "cost": None, "plan_length": 0, "uses_removed": []}
    steps = plan_steps(plan)
    gone = removed_operators(run_dir / report_name)
    record = {"plan_file": plan.name, "plan_length": len(steps),
              "uses_removed": sorted({s for i, s in enumerate(steps) if s in gone and i >= gone[s]})}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            status, reason, cost = up_validate(domain, problem, plan)
    except Exception as error:  # the validator's own failure is reported, not raised
        status, reason, cost = "error", f"{type(error).__name__}: {error}"[:500], None
    if status == "valid" and record["uses_removed"]:
        status, reason = "invalid", "plan uses removed operators"
    fd_cost = re.search(r"; cost = (\d+)", plan.read_text())
    record.update(status=status, reason=reason, cost=cost, fd_cost=int(fd_cost.group(1)) if fd_cost else None)
    if status == "valid" and record["fd_cost"] is not None and cost is not None and cost != record["fd_cost"]:
        record.update(status="invalid", reason=f"cost mismatch: validator {cost}, planner {record['fd_cost']}")
    return record


def without_config_space() -> None:
    """A stand-in for ConfigSpace, which UP's engines import (and scipy.stats with it: about 3 s of CPU per
    validation, more than the validation) only to type ``Engine.get_configuration_space``, a tuning API that
    validation never calls. Only for the command: a process that imported this module keeps the real one."""
    if "ConfigSpace" not in sys.modules:
        stand_in = types.ModuleType("ConfigSpace")
        stand_in.ConfigurationSpace = type("ConfigurationSpace", (), {})
        sys.modules["ConfigSpace"] = stand_in


def main(argv: list[str] | None = None) -> int:
    without_config_space()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("domain", type=Path)
    parser.add_argument("problem", type=Path)
    parser.add_argument("--plan", default="sas_plan")
    parser.add_argument("--report", default="adversary.json")
    parser.add_argument("--out", default="validation.json")
    parser.add_argument("--dir", type=Path, default=Path("."))
    args = parser.parse_args(argv)
    record = validate(args.domain, args.problem, args.dir, args.plan, args.report)
    (args.dir / args.out).write_text(json.dumps(record, indent=2) + "\n")
    print(f"validation: {record['status']} {record.get('reason', '')}".rstrip())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
