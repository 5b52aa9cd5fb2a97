#! /usr/bin/env python3
"""Two attack runs started together in one directory: does one use the other's output.sas?

Each round starts two `list` attacks on air-cargo p02 at once, with their own plan file and
report but FD's default output.sas. It counts runs refused (exit 36, "another run"), runs whose
plan uses an operator their own report lists as removed (they searched the other's task), and
runs that failed otherwise. `REPO` is any checkout with a .venv, so the figure can be taken
before and after a change: `python misc/benchmarks/two_runs_one_dir.py REPO [--rounds N]`.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

# Both remove operators of the unattacked optimal plan, so a run searching the other's task shows.
SPECS = {"a": "k=2,method=list,ops=(load c1 p1 sfo)(load c2 p2 jfk)",
         "b": "k=2,method=list,ops=(load c1 p2 sfo)(load c2 p1 jfk)"}


def one_round(repo: Path, directory: Path) -> dict[str, str]:
    """Start both runs at once; each one's outcome: refused, own-removed-in-plan, ok or failed."""
    air_cargo = repo / "examples" / "air-cargo"
    runs = {}
    for name, spec in SPECS.items():
        cmd = [str(repo / ".venv" / "bin" / "python"), str(repo / "fast-downward.py"), "--plan-file", f"{name}.plan",
               "--adversary", spec, "--adversary-report", f"{name}.json", str(air_cargo / "domain.pddl"),
               str(air_cargo / "p02.pddl"), "--search", "astar(lmcut())"]
        runs[name] = subprocess.Popen(cmd, cwd=directory, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    outcome = {}
    for name, run in runs.items():
        _, stderr = run.communicate(timeout=300)
        if run.returncode == 36 and "another run" in stderr:
            outcome[name] = "refused"
        elif run.returncode == 0:
            removed = set(json.loads((directory / f"{name}.json").read_text())["removed"])
            plan = {line for line in (directory / f"{name}.plan").read_text().splitlines() if line.startswith("(")}
            outcome[name] = "own-removed-in-plan" if removed & plan else "ok"
        else:
            lines = stderr.strip().splitlines()
            outcome[name] = f"failed {run.returncode}: {lines[-1] if lines else ''}"
    return outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("repo", type=Path)
    parser.add_argument("--rounds", type=int, default=8)
    args = parser.parse_args()
    totals: dict[str, int] = {}
    for number in range(1, args.rounds + 1):
        with tempfile.TemporaryDirectory(prefix="two-runs-") as directory:
            outcome = one_round(args.repo.resolve(), Path(directory))
        print(f"round {number}: {outcome}", flush=True)
        for result in outcome.values():
            kind = result.split(":")[0]
            totals[kind] = totals.get(kind, 0) + 1
    print(json.dumps({"rounds": args.rounds, "runs": totals}))


if __name__ == "__main__":
    main()
