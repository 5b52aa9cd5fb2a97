#! /usr/bin/env python3
"""Window tables on unseen instances: built on one half of a domain's instances, attacking the other half.

  .venv/bin/python misc/benchmarks/window_generalization.py [--domains D ...] [--per-domain 8]
      [--agent-limit 60] [--attack-limit 60] [--build-limit 280] [--out DIR]

For each domain, its instances (those the paper's agent solves in the shared baseline sweep, fastest
first, up to --per-domain) are split by position: A = 1st, 3rd, ..., B = 2nd, 4th, .... Table A is
built by build-window-table.py (Algorithm 1) from tasks derived from A's first instance, the way the
shipped tables were built from one instance, with the shipped table's settings (tasks, keep, search,
h); table B likewise from B's first. Then window with `cut=none,k=4` attacks every instance of B with
table A and every instance of A with table B, so no attacked instance is a training task or the
instance the training tasks came from. The shipped table attacks the same instances for reference
(it was built from one of them or from others: the `shipped_source` column says whether this is its
source). The paper's agent then plans with the first j removals, j = 1..4 (window_strength.py: success
= its cost rises or it finds no plan). Rows go to DIR/rows.tsv, the summary to DIR/summary.md.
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
from tasks import REPO, domain_file, solved_instances  # noqa: E402
from window_strength import PAPER, add_attack_arguments, attack_instance  # noqa: E402

SHIPPED = REPO / "src" / "translate" / "tables"
SUCCESS = ("raised", "unsolvable", "no-plan")


def build_table(domain: str, source: Path, out: Path, limit: float) -> tuple[Path, float]:
    """A table from tasks derived from `source`, with the shipped table's settings; its path and build seconds."""
    shipped = json.loads((SHIPPED / f"{domain}.json").read_text())
    parameters, attack = shipped["parameters"], shipped.get("attack", {})
    command = [sys.executable, str(REPO / "build-window-table.py"), "--domain", str(domain_file(source)),
               "--derive-from", str(source), "--out", str(out), "--tasks", str(parameters["tasks"]),
               "--keep", str(parameters["keep"]), "--time-limit", str(limit), "--quiet"]
    for key in ("search", "h"):
        if key in attack:
            command += [f"--{key}", attack[key]]
    start = time.monotonic()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    return out, time.monotonic() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_attack_arguments(parser)
    parser.add_argument("--build-limit", type=float, default=280.0, help="seconds per table build")
    parser.add_argument("--out", type=Path, default=Path("window-generalization"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows: list[dict] = []
    for domain in args.domains:
        instances = solved_instances(domain, args.per_domain)
        halves = {"A": instances[0::2], "B": instances[1::2]}
        if not halves["A"] or not halves["B"]:
            print(f"{domain}: fewer than 2 solved instances, skipped", file=sys.stderr)
            continue
        tables = {}
        for name, half in halves.items():
            tables[name], seconds = build_table(domain, half[0], args.out / f"{domain}-{name}.json", args.build_limit)
            print(f"{domain}: table {name} from {half[0].name} in {seconds:.1f} s", file=sys.stderr, flush=True)
        source = json.loads((SHIPPED / f"{domain}.json").read_text())["parameters"].get("source", "")
        for trained, attacked in (("A", "B"), ("B", "A")):
            specs = {f"table {trained}": f"k=4,cut=none,table={tables[trained]}", "shipped": "k=4,cut=none"}
            for problem in halves[attacked]:
                for row in attack_instance(problem, args.agent_limit, args.attack_limit, list(specs), specs):
                    row.update(domain=domain, split=f"{trained}->{attacked}",
                               shipped_source=problem.name in source.split())
                    rows.append(row)
                    print("\t".join(f"{k}={v}" for k, v in row.items()), flush=True)
    keys = ["domain", "split", "problem", "method", "k", "removed", "base_cost", "cost", "outcome", "attack_s",
            "matches", "shipped_source", "skipped"]
    (args.out / "rows.tsv").write_text("\t".join(keys) + "\n" + "".join(
        "\t".join(str(r.get(key, "")) for key in keys) + "\n" for r in rows))
    text = summary(rows)
    (args.out / "summary.md").write_text(text)
    print(text)


def summary(rows: list[dict]) -> str:
    """Per domain and split: success % at each k for the held-out table and the shipped one, and the
    share of instances attacked successfully at some k <= 4 (the paper's figure)."""
    lines = ["| domain | split | table | instances | k=1 | k=2 | k=3 | k=4 | any k (paper) |",
             "|---|---|---|---|---|---|---|---|---|"]
    attacked = [r for r in rows if "method" in r]
    for domain in dict.fromkeys(r["domain"] for r in attacked):
        for split in ("A->B", "B->A"):
            for method in (f"table {split[0]}", "shipped"):
                mine = [r for r in attacked if (r["domain"], r["split"], r["method"]) == (domain, split, method)]
                if not mine:
                    continue
                cells = []
                for k in range(1, 5):
                    cell = [r for r in mine if r["k"] == k]
                    cells.append(f"{100 * sum(r['outcome'] in SUCCESS for r in cell) / len(cell):.0f} %" if cell else "-")
                problems = {r["problem"] for r in mine}
                hit = {r["problem"] for r in mine if r["outcome"] in SUCCESS}
                lines.append(f"| {domain} | {split} | {method} | {len(problems)} | " + " | ".join(cells) +
                             f" | {100 * len(hit) / len(problems):.0f} % ({PAPER.get(domain, float('nan')):.2f}) |")
    seconds = [r["attack_s"] for r in attacked]
    if seconds:
        lines.append(f"\nmedian attack seconds: {statistics.median(seconds):.2f}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
