"""The driver options we add to FD's: `--adversary SPEC` and `--adversary-report FILE`.

They are taken out of the command line before FD's own argument parser sees it, so every
FD option keeps its meaning; the SPEC is validated here, before anything runs. The adversary is
imported only when a run asks for it: a plain FD run loads none of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from adversarial_translate.errors import UsageError

if TYPE_CHECKING:
    from adversarial_translate.adversary.core.spec import AdversarySpec

ADVERSARY = "--adversary"
REPORT = "--adversary-report"
PDDL = "--adversary-pddl"


@dataclass
class AdversaryOptions:
    spec: AdversarySpec
    report: Path | None
    pddl_dir: Path | None = None  # where the attacked domain.pddl and problem.pddl go

    @property
    def online(self) -> bool:
        """mode=online: the search step is the execution loop (driver/online_search.py)."""
        return self.spec.options.get("mode") == "online"


def method_help() -> str:
    """Our options and every method's keys, printed before FD's own --help."""
    from adversarial_translate.adversary.core.spec import COMMON_KEYS
    from adversarial_translate.adversary.methods import DEFAULT_METHOD, METHODS
    from adversarial_translate.adversary.online.keys import OWN_KEYS
    from adversarial_translate.adversary.threat_model import THREAT_KEYS

    lines = [f"""adversary options (adversarial-downward):
  {ADVERSARY} SPEC         remove up to k grounded operators before search. SPEC is
                        comma-separated key=value: k=INT (required), method=NAME
                        (default {DEFAULT_METHOD}), seed=INT, time-limit=SECONDS and
                        method keys. Methods: {', '.join(METHODS)}.
  {REPORT} FILE  JSON report (default: adversary.json beside the plan file)
  {PDDL} DIR     also write the attacked task as DIR/domain.pddl and DIR/problem.pddl
                        (SPEC key pddl=positive: for planners without negative preconditions)
""", "  common keys: " + ", ".join(f"{key.name} ({key.help})" for key in COMMON_KEYS),
             "  threat-model keys: " + ", ".join(f"{key.name} ({key.help})" for key in THREAT_KEYS),
             "  mode=online keys: " + ", ".join(f"{key.name} ({key.help})" for key in OWN_KEYS)
             + "; and the planner keys of blackbox's own model"]
    for name, cls in METHODS.items():
        keys = ", ".join(key.name for key in cls.keys) or "none"
        lines.append(f"  method {name}: {cls.summary}; keys: {keys}")
    return "\n".join(lines) + "\n"


def split_adversary_args(argv: list[str]) -> tuple[list[str], AdversaryOptions | None]:
    """Remove our options from argv; return FD's argv and our options (None: plain FD).

    Raises UsageError (or SpecError, one of its kinds) for a missing value or a bad SPEC."""
    remaining: list[str] = []
    values: dict[str, str] = {}
    position = 0
    while position < len(argv):
        arg = argv[position]
        name, has_value, value = arg.partition("=")
        if name in (ADVERSARY, REPORT, PDDL):
            if not has_value:
                if position + 1 >= len(argv):
                    raise UsageError(f"{name} needs a value")
                position += 1
                value = argv[position]
            if name in values:
                raise UsageError(f"{name} given twice")
            values[name] = value
        else:
            remaining.append(arg)
        position += 1
    if ADVERSARY not in values:
        for option in (REPORT, PDDL):
            if option in values:
                raise UsageError(f"{option} needs {ADVERSARY}")
        return remaining, None
    from adversarial_translate.adversary.attack import parse

    spec = parse(values[ADVERSARY])
    report = Path(values[REPORT]) if REPORT in values else None
    pddl_dir = Path(values[PDDL]) if PDDL in values else None
    if pddl_dir is not None and pddl_dir.exists() and not pddl_dir.is_dir():
        raise UsageError(f"{PDDL} {pddl_dir}: not a directory")
    if pddl_dir is not None and spec.options.get("mode") == "online":
        raise UsageError(f"{PDDL} does not apply to mode=online (the removals depend on the agent's run)")
    return remaining, AdversaryOptions(spec, report, pddl_dir)
