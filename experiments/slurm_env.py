"""A lab Slurm environment configured by environment variables, and the choice local vs Slurm.

Variables (all optional):
  ADV_SLURM_PARTITION, ADV_SLURM_QOS            partition and QOS (default: "debug", "normal")
  ADV_SLURM_MEMORY_PER_CPU                      e.g. "3872M" (default: memory limit + 512M)
  ADV_SLURM_TIME_LIMIT_PER_TASK                 sbatch --time (default "0": no limit)
  ADV_SLURM_CPUS_PER_TASK, ADV_SLURM_MAX_TASKS  (default 1, 1000)
  ADV_SLURM_EXPORT                              comma-separated extra variables to export to the jobs
  ADV_SLURM_SETUP                               bash lines run first in each job (default: activate the venv)
  ADV_SLURM_EMAIL, ADV_SLURM_EXTRA_OPTIONS      mail on the last step; extra "#SBATCH ..." lines
Always exported: PATH, VIRTUAL_ENV, PYTHONPATH, DOWNWARD_BENCHMARKS and every ADV_EXP_* variable that is set.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from lab.environments import LocalEnvironment, SlurmEnvironment

BASE_EXPORT = ["PATH", "VIRTUAL_ENV", "PYTHONPATH", "DOWNWARD_BENCHMARKS"]


def _var(name: str, default: str | None = None) -> str | None:
    return os.environ.get(f"ADV_SLURM_{name}", default)


def exported_variables() -> list[str]:
    """Names of the variables the jobs get: the fixed ones, ADV_EXP_*, ADV_SLURM_EXPORT; only those set."""
    extra = [v.strip() for v in (_var("EXPORT") or "").split(",") if v.strip()]
    ours = sorted(v for v in os.environ if v.startswith("ADV_EXP_"))
    names = BASE_EXPORT + ours + extra
    return [n for i, n in enumerate(names) if n in os.environ and n not in names[:i]]


def venv_setup() -> str:
    """Bash that activates the virtual environment of the running interpreter (if it is one)."""
    if sys.prefix == sys.base_prefix:
        return ""
    activate = Path(sys.prefix) / "bin" / "activate"
    return f"source '{activate}'" if activate.is_file() else ""


class EnvSlurmEnvironment(SlurmEnvironment):
    """lab's SlurmEnvironment with every cluster setting taken from ADV_SLURM_* variables."""

    DEFAULT_PARTITION = "debug"
    DEFAULT_QOS = "normal"
    DEFAULT_MEMORY_PER_CPU = "4096M"
    MAX_TASKS = 1000

    def __init__(self, memory_limit_mb: int | None = None, **kwargs: object) -> None:
        default_mem = f"{memory_limit_mb + 512}M" if memory_limit_mb else self.DEFAULT_MEMORY_PER_CPU
        self.MAX_TASKS = int(_var("MAX_TASKS", str(self.MAX_TASKS)))
        kwargs.setdefault("partition", _var("PARTITION", self.DEFAULT_PARTITION))
        kwargs.setdefault("qos", _var("QOS", self.DEFAULT_QOS))
        kwargs.setdefault("memory_per_cpu", _var("MEMORY_PER_CPU", default_mem))
        kwargs.setdefault("time_limit_per_task", _var("TIME_LIMIT_PER_TASK", "0"))
        kwargs.setdefault("cpus_per_task", int(_var("CPUS_PER_TASK", "1")))
        kwargs.setdefault("export", exported_variables())
        kwargs.setdefault("setup", _var("SETUP", venv_setup()))
        kwargs.setdefault("email", _var("EMAIL"))
        kwargs.setdefault("extra_options", _var("EXTRA_OPTIONS"))
        super().__init__(**kwargs)

    @classmethod
    def is_present(cls) -> bool:
        return shutil.which("sbatch") is not None


def make_environment(kind: str, processes: int, memory_limit_mb: int):
    """LocalEnvironment(processes) for "local", EnvSlurmEnvironment for "slurm"."""
    if kind == "slurm":
        return EnvSlurmEnvironment(memory_limit_mb=memory_limit_mb)
    if kind != "local":
        sys.exit(f"ADV_EXP_ENVIRONMENT must be 'local' or 'slurm', not {kind!r}")
    return LocalEnvironment(processes=processes)
