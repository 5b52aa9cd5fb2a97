#! /usr/bin/env python
"""Robustness-suite generation time: `make-robustness-suite.py` over the paper's 7 domains, per SPEC.

    .venv/bin/python misc/benchmarks/suite_generation.py --out /tmp/suites --k 1,2,3 --spec "" "keep=solvable"

One run of the command per domain and SPEC (its wall time is the figure), then a Markdown table from the
manifests: attacks done and failed, attacks that timed out, certified unsolvable tasks, tasks whose cost
rose (proved by an exact method) or that the adversary made unsolvable,
attacks that removed anything, the median and largest attack time. Reruns resume.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from tasks import PAPER_DOMAINS, REPO, benchmarks_root, smallest_problems  # noqa: E402

SCRIPT = REPO / "make-robustness-suite.py"


def generate(domain: str, spec: str, args: argparse.Namespace) -> float:
    out = args.out / (spec.replace("=", "-").replace(",", "_") or "default")
    command = [sys.executable, str(SCRIPT), str(benchmarks_root() / domain), "--k", args.k, "--out", str(out),
               "--jobs", str(args.jobs), "--time-limit", str(args.time_limit)]
    if spec:
        command += ["--spec", spec]
    if args.per_domain:
        command += ["--only", *(p.name for p in smallest_problems(domain, args.per_domain))]
    started = time.monotonic()
    subprocess.run(command, stdout=subprocess.DEVNULL, check=False)
    return time.monotonic() - started


def summary(out: Path, domain: str) -> dict:
    entries = [e for manifest in sorted(out.glob(f"{domain}-k*/manifest.json"))
               for e in json.loads(manifest.read_text())["tasks"].values()]
    done = [e for e in entries if e["status"] == "done"]
    times = [e["adversary_time_s"] for e in done]
    rose = [e for e in done if e["attacked_unsolvable"] is False and e["attacked_optimum"] is not None
            and e["base_cost"] is not None and e["attacked_optimum"] > e["base_cost"]]
    return {"attacks": len(done), "errors": len(entries) - len(done),
            "timed_out": sum(bool(e["timed_out"]) for e in done),
            "unsolvable": sum(bool(e["attacked_unsolvable"]) for e in done),
            "certified": sum(e["certified_unsolvable"] for e in done), "proved_rise": len(rose),
            "removing": sum(bool(e["removed"]) for e in done),
            "median_s": statistics.median(times) if times else None, "max_s": max(times, default=None)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--k", default="1,2,3")
    parser.add_argument("--spec", nargs="+", default=["", "keep=solvable"])
    parser.add_argument("--domains", nargs="+", default=list(PAPER_DOMAINS))
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--per-domain", type=int, default=0, help="only the N smallest tasks per domain (0: all)")
    parser.add_argument("--time-limit", type=float, default=60)
    args = parser.parse_args()
    rows = []
    for spec in args.spec:
        for domain in args.domains:
            seconds = generate(domain, spec, args)
            out = args.out / (spec.replace("=", "-").replace(",", "_") or "default")
            rows.append({"spec": spec or "(default)", "domain": domain, "seconds": round(seconds, 1),
                         **summary(out, domain)})
            print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    columns = ["spec", "domain", "seconds", "attacks", "errors", "timed_out", "unsolvable", "certified",
               "proved_rise", "removing", "median_s", "max_s"]
    print("| " + " | ".join(columns) + " |")
    print("|" + "---|" * len(columns))
    for row in rows:
        print("| " + " | ".join("-" if row[c] is None else str(row[c]) for c in columns) + " |")
    (args.out / "suite_generation.json").write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
