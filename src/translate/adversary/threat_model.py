"""From the SPEC's threat-model keys to the removal model of one attack (see core/removal.py).

`surface=`/`surface-file=` restrict the operators the adversary controls, `units-file=` groups them
into named units with costs, `keep=solvable` forbids leaving no plan, and a Stackelberg-planning
task (`format=stackelberg`, detected from `fix_*`/`attack_*` action names) turns its leader actions
into the units and its follower actions into the agent's task.
"""

from __future__ import annotations

import json
from pathlib import Path

from fast_downward.translate.sas_tasks import SASTask

from ..errors import SpecError
from . import stackelberg
from .core.removal import RemovalModel, Unit, plain_model
from .core.spec import AdversarySpec, Key, choice, text_value
from .core.surface import admitted, parse_patterns, read_patterns

THREAT_KEYS: tuple[Key, ...] = (
    Key("surface", text_value, None, "operators the adversary controls, e.g. (drive-truck * * *)(fly * * jfk)"),
    Key("surface-file", text_value, None, "a file of surface patterns"),
    Key("units-file", text_value, None, "JSON: named removal units, each operator patterns and a cost"),
    Key("keep", choice("any", "solvable"), "any", "solvable: the attacked task must keep a plan"),
    Key("format", choice("auto", "plain", "stackelberg"), "auto",
        "stackelberg: fix_* actions are the adversary's units, attack_* the agent's task (auto: detected)"),
)


def build(task: SASTask, spec: AdversarySpec) -> RemovalModel:
    """The model for `task` (a Stackelberg task becomes its follower task here, in place)."""
    options = spec.options
    keep = options.get("keep") == "solvable"
    fmt = options.get("format", "auto")
    if fmt == "stackelberg" or (fmt == "auto" and stackelberg.is_stackelberg(task)):
        leaders = len(task.operators)
        units = stackelberg.split_task(task)
        model = RemovalModel(units, spec.k, keep, "stackelberg", None, len(task.operators))
        model.notes.append(f"Stackelberg task: {len(units)} leader actions are the units, the "
                           f"{len(task.operators)} follower actions of {leaders} the agent's task")
        return _restricted(model, task, options)
    names = [op.name for op in task.operators]
    if options.get("units-file"):
        model = RemovalModel(_read_units(options["units-file"], names), spec.k, keep, "named",
                             options["units-file"], len(names))
        return _restricted(model, task, options)
    return _restricted(plain_model(names, spec.k, keep), task, options)


def _restricted(model: RemovalModel, task: SASTask, options: dict) -> RemovalModel:
    """The model's units that lie within the surface (a unit is in when all its operators are)."""
    if options.get("surface") and options.get("surface-file"):
        raise SpecError("give surface= or surface-file=, not both")
    text = options.get("surface") or (read_patterns(options["surface-file"]) if options.get("surface-file") else None)
    if text is None:
        return model
    inside = set(admitted(parse_patterns(text), [op.name for op in task.operators]))
    units = [unit for unit in model.units if unit.operators and unit.operators <= inside]
    if not units:
        raise SpecError(f"the surface {text.strip()} admits no removal unit")
    restricted = RemovalModel(units, model.budget, model.keep_solvable, model.kind,
                              options.get("surface") or options.get("surface-file"), model.operator_count)
    restricted.notes = model.notes
    return restricted


def _read_units(path: str, names: list[str]) -> list[Unit]:
    """`{"units": [{"name": ..., "operators": ["(drive * a b)", ...], "cost": 3}, ...]}`."""
    try:
        data = json.loads(Path(path).read_text())
        entries = data["units"]
        units = []
        for entry in entries:
            name, cost = str(entry["name"]), entry.get("cost", 1)
            if type(cost) is not int or cost < 1:
                raise ValueError(f"unit {name!r}: cost must be an integer >= 1, got {cost!r}")
            patterns = parse_patterns("".join(str(p) for p in entry["operators"]))
            units.append(Unit(name, frozenset(admitted(patterns, names)), cost))
    except SpecError as error:
        raise SpecError(f"units-file {path}: {error}") from None
    except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError) as error:
        raise SpecError(f"units-file {path} cannot be used: {getattr(error, 'strerror', None) or error}") from None
    if not units:
        raise SpecError(f"units-file {path} lists no units")
    return units
