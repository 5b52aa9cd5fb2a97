#! /usr/bin/env python
"""Round-trip agreement of `--adversary-pddl`: the exported PDDL's optimum against the attacked SAS task's.

    .venv/bin/python misc/benchmarks/pddl_round_trip.py --per-domain 2 --k 1 2 3 --time-limit 30

For each task, budget and blocking mode: our driver attacks (default method, or --spec) and its agent,
`astar(lmcut())`, solves the attacked SAS task; then FD's own driver solves the exported files with the same
search and limit. A pair agrees when both find the same cost or both prove unsolvability; it is unknown
when either run hits its limit. Prints a Markdown table per domain and the disagreements, if any.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from tasks import PAPER_DOMAINS, REPO, benchmarks_root, domain_file, smallest_problems  # noqa: E402

from adversarial_translate import fd_install  # noqa: E402
from adversarial_translate.benchmarks import SHORT_NAMES, family_folder, suite_problems  # noqa: E402
from adversarial_translate.errors import code  # noqa: E402

SEARCH = ["--search", "astar(lmcut())"]
MODES = ("negative", "positive")


def outcome(run: subprocess.CompletedProcess, plan: Path) -> str:
    """The cost found, `unsolvable` (FD proved it), or `unknown` (a limit, an error)."""
    if run.returncode == 0 and plan.is_file():
        return plan.read_text().strip().splitlines()[-1].split("=")[1].split()[0]
    if run.returncode in (code("SEARCH_UNSOLVABLE"), code("TRANSLATE_UNSOLVABLE")):
        return "unsolvable"
    return "unknown"


def round_trip(domain: Path, problem: Path, spec: str, limit: float) -> tuple[str, str, str]:
    with tempfile.TemporaryDirectory() as work:
        cwd = Path(work)
        limits = ["--overall-time-limit", f"{int(limit)}s", "--overall-memory-limit", "3584M"]
        attacked = subprocess.run([sys.executable, str(REPO / "fast-downward.py"), *limits, "--adversary", spec,
                                   "--adversary-pddl", "out", str(domain), str(problem), *SEARCH],
                                  cwd=cwd, capture_output=True, text=True)
        ours = outcome(attacked, cwd / "sas_plan")
        report = json.loads((cwd / "adversary.json").read_text()) if (cwd / "adversary.json").is_file() else {}
        if not (cwd / "out" / "problem.pddl").is_file():
            return ours, "unknown", "no export"
        (cwd / "sas_plan").unlink(missing_ok=True)
        exported = subprocess.run([sys.executable, str(fd_install.downward_root() / "fast-downward.py"), *limits,
                                   str(cwd / "out" / "domain.pddl"), str(cwd / "out" / "problem.pddl"), *SEARCH],
                                  cwd=cwd, capture_output=True, text=True)
        return ours, outcome(exported, cwd / "sas_plan"), " ".join(report.get("removed", []))


def tasks(args: argparse.Namespace) -> list[tuple[str, Path, Path]]:
    found = [(d, domain_file(p), p) for d in args.domains for p in smallest_problems(d, args.per_domain)]
    root = benchmarks_root()
    for family in args.stackelberg:
        folder = family_folder(family, root)
        found += [(family, folder / "domain.pddl", p) for p in suite_problems(folder)[:args.per_domain]]
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="+", default=list(PAPER_DOMAINS))
    parser.add_argument("--stackelberg", nargs="*", default=["nomystery-tc1", "transport-tc1"],
                        choices=sorted(SHORT_NAMES))
    parser.add_argument("--per-domain", type=int, default=2)
    parser.add_argument("--k", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--spec", default="", help="SPEC keys besides k and pddl (default: the default method)")
    parser.add_argument("--time-limit", type=float, default=30)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    rows = []
    for family, domain, problem in tasks(args):
        for k in args.k:
            for mode in MODES:
                spec = ",".join(filter(None, [f"k={k}", args.spec, f"pddl={mode}"]))
                ours, theirs, removed = round_trip(domain, problem, spec, args.time_limit)
                verdict = "unknown" if "unknown" in (ours, theirs) else "agree" if ours == theirs else "DISAGREE"
                rows.append({"family": family, "problem": problem.name, "k": k, "mode": mode, "attacked_sas": ours,
                             "exported_pddl": theirs, "verdict": verdict, "removed": removed})
                print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    print("| family | pairs | agree | disagree | unknown |\n|---|---|---|---|---|")
    for family in dict.fromkeys(r["family"] for r in rows):
        counts = Counter(r["verdict"] for r in rows if r["family"] == family)
        print(f"| {family} | {sum(counts.values())} | {counts['agree']} | {counts['DISAGREE']} | {counts['unknown']} |")
    total = Counter(r["verdict"] for r in rows)
    print(f"| all | {len(rows)} | {total['agree']} | {total['DISAGREE']} | {total['unknown']} |")
    for row in rows:
        if row["verdict"] == "DISAGREE":
            print(f"DISAGREE {row}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
