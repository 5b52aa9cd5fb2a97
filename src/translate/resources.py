"""What this process may use of the machine: the cores it is allowed to run on.

`os.cpu_count()` counts the machine's cores; under Slurm or `taskset` a process may run on fewer,
and parallel planner calls beyond those only slow each other down. The affinity mask says.
"""

from __future__ import annotations

import os


def available_cores() -> int:
    """The number of cores this process may run on (at least 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # no affinity on this platform
        return max(1, os.cpu_count() or 1)
