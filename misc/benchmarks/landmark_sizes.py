#! /usr/bin/env python3
"""How fragile are the paper domains? The smallest delete-relaxation landmark per instance.

A landmark of s operators means s removals make the task provably unsolvable (h^max infinite);
it is what `exact`, `min-unsolvable` and the window method's `cut=landmark` look for first.

  .venv/bin/python misc/benchmarks/landmark_sizes.py [--per-domain 8] [--max-size 4]
"""

from __future__ import annotations

import argparse
import time
from collections import Counter

from tasks import PAPER_DOMAINS, smallest_problems, translate_task

from adversarial_translate.adversary.relaxed.reachability import RelaxedTask
from adversarial_translate.adversary.relaxed.landmarks import RelaxedLandmarks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domains", nargs="*", default=list(PAPER_DOMAINS))
    parser.add_argument("--per-domain", type=int, default=8, help="0: every instance")
    parser.add_argument("--max-size", type=int, default=4)
    parser.add_argument("--time-limit", type=float, default=20.0, help="seconds per instance")
    args = parser.parse_args()
    print("| domain | problem | operators | smallest landmark | relaxed plans | seconds |")
    print("|---|---|---|---|---|---|")
    sizes: dict[str, Counter] = {}
    for domain in args.domains:
        sizes[domain] = Counter()
        for problem in smallest_problems(domain, args.per_domain or 10**6):
            task = translate_task(problem)
            start = time.monotonic()
            landmarks = RelaxedLandmarks(RelaxedTask(task))
            found, proved = landmarks.smallest(args.max_size, lambda: time.monotonic() - start > args.time_limit)
            size = str(len(found)) if found is not None else (f"> {args.max_size}" if proved else "timeout")
            sizes[domain][size] += 1
            print(f"| {domain} | {problem.name} | {len(task.operators)} | {size} | {len(landmarks.plans)} | "
                  f"{time.monotonic() - start:.2f} |", flush=True)
    print()
    for domain, counter in sizes.items():
        print(f"{domain}: " + ", ".join(f"size {size}: {count}" for size, count in sorted(counter.items())))


if __name__ == "__main__":
    main()
