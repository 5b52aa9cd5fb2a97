"""From the SPEC's threat-model keys to the removal model of one attack (see core/removal.py).

`surface=`/`surface-file=` restrict the operators the adversary controls, `units-file=` groups them
into named units with costs, `unit=fact` makes the static facts of the PDDL initial state the units
(see static_facts.py), `keep=solvable` forbids leaving no plan, and a Stackelberg-planning task
(`format=stackelberg`, detected from `fix_*`/`attack_*` action names) turns its leader actions into
the units and its follower actions into the agent's task.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Callable

from fast_downward.translate.sas_tasks import SASTask

from ..errors import SpecError, TranslateError
from . import stackelberg
from .core.removal import RemovalModel, Unit, plain_model
from .core.spec import AdversarySpec, Key, choice, text_value
from .core.surface import admitted, parse_patterns, read_patterns
from .static_facts import PddlFiles, StaticFacts, read_static_facts

THREAT_KEYS: tuple[Key, ...] = (
    Key("surface", text_value, None, "operators the adversary controls, e.g. (drive-truck * * *)(fly * * jfk)"),
    Key("surface-file", text_value, None, "a file of surface patterns"),
    Key("unit", choice("operator", "fact"), "operator",
        "fact: the adversary deletes static facts of the initial state, e.g. (connected a b), and every "
        "operator that needs one; the surface then names facts"),
    Key("units-file", text_value, None, "JSON: named removal units, each operator patterns and/or facts and a cost"),
    Key("keep", choice("any", "solvable"), "any", "solvable: the attacked task must keep a plan"),
    Key("format", choice("auto", "plain", "stackelberg"), "auto",
        "stackelberg: fix_* actions are the adversary's units, attack_* the agent's task (auto: detected)"),
)


def build(task: SASTask, spec: AdversarySpec, pddl: PddlFiles | None = None) -> RemovalModel:
    """The model for `task` (a Stackelberg task becomes its follower task here, in place); `pddl`, the
    domain and problem files, is read only for static facts (unit=fact, facts in a units file)."""
    options = spec.options
    keep = options.get("keep") == "solvable"
    by_fact = options.get("unit") == "fact"
    fmt = options.get("format", "auto")
    pruned = fmt != "plain" and stackelberg.leaders_pruned(task, pddl[0] if pddl else None)
    if fmt == "stackelberg" or (fmt == "auto" and stackelberg.is_stackelberg(task)) or pruned:
        if by_fact:
            raise SpecError("unit=fact does not apply to a Stackelberg task: its leader actions are the units")
        leaders = len(task.operators)
        units = stackelberg.split_task(task, leaders_optional=pruned)
        model = RemovalModel(units, spec.k, keep, "stackelberg", None, len(task.operators))
        model.notes.append(f"Stackelberg task: {len(units)} leader actions are the units, the "
                           f"{len(task.operators)} follower actions of {leaders} the agent's task"
                           + ("; the translator kept no leader action (none is applicable or relevant), so "
                              "nothing can be removed" if pruned else ""))
        return _restricted(model, task, options)
    names = [op.name for op in task.operators]
    facts = _static_facts(pddl, names)
    if options.get("units-file"):
        units, notes = _read_units(options["units-file"], names, facts, by_fact)
        model = RemovalModel(units, spec.k, keep, "fact" if by_fact else "named", options["units-file"], len(names))
        model.notes.extend(notes)
    elif by_fact:
        units = facts().units()
        if not units:
            raise SpecError("unit=fact: no operator needs a static fact of the initial state")
        model = RemovalModel(units, spec.k, keep, "fact", None, len(names))
    else:
        model = plain_model(names, spec.k, keep)
    return _restricted(model, task, options, facts if by_fact else None)


def _static_facts(pddl: PddlFiles | None, names: list[str]) -> Callable[[], StaticFacts]:
    """The task's static facts, read from the PDDL files when first asked for (most runs never ask)."""
    @functools.cache
    def read() -> StaticFacts:
        if pddl is None:
            raise SpecError("unit=fact and facts in a units file need the PDDL files, which this run does not have")
        return read_static_facts(pddl, names)
    return read


def _restricted(model: RemovalModel, task: SASTask, options: dict,
                facts: Callable[[], StaticFacts] | None = None) -> RemovalModel:
    """The model's units that lie within the surface (a unit is in when all its operators are; with
    unit=fact, `facts` given, when all its facts are)."""
    if options.get("surface") and options.get("surface-file"):
        raise SpecError("give surface= or surface-file=, not both")
    text = options.get("surface") or (read_patterns(options["surface-file"]) if options.get("surface-file") else None)
    if text is None:
        return model
    if facts is not None:
        inside_facts = set(facts().matching(text))
        units = [unit for unit in model.units if unit.facts and set(unit.facts) <= inside_facts]
    else:
        inside = set(admitted(parse_patterns(text), [op.name for op in task.operators]))
        units = [unit for unit in model.units if unit.operators and unit.operators <= inside]
    if not units:
        raise SpecError(f"the surface {text.strip()} admits no removal unit")
    restricted = RemovalModel(units, model.budget, model.keep_solvable, model.kind,
                              options.get("surface") or options.get("surface-file"), model.operator_count)
    restricted.notes = model.notes
    return restricted


def _read_units(path: str, names: list[str], facts: Callable[[], StaticFacts],
                facts_only: bool) -> tuple[list[Unit], list[str]]:
    """`{"units": [{"name": ..., "operators": ["(drive * a b)", ...], "facts": ["(connected a b)"], "cost": 3}]}`:
    the units (a unit removes its operators and those its facts' deletion takes away) and notes on
    units that remove nothing."""
    units, empty = [], []
    try:
        data = json.loads(Path(path).read_text())
        for entry in data["units"]:
            name, cost = str(entry["name"]), entry.get("cost", 1)
            if type(cost) is not int or cost < 1:
                raise ValueError(f"unit {name!r}: cost must be an integer >= 1, got {cost!r}")
            operators, listed = entry.get("operators", []), entry.get("facts", [])
            if not isinstance(operators, list) or not isinstance(listed, list):
                raise ValueError(f"unit {name!r}: operators and facts must be lists")
            if not operators and not listed:
                raise ValueError(f"unit {name!r} lists neither operators nor facts")
            if facts_only and operators:
                raise ValueError(f"unit {name!r} lists operators; with unit=fact a unit lists facts only")
            removed = set(admitted(parse_patterns("".join(map(str, operators))), names)) if operators else set()
            deleted = facts().matching("".join(map(str, listed))) if listed else []
            removed.update(op for fact in deleted for op in facts().needs.get(fact, ()))
            if removed:
                units.append(Unit(name, frozenset(removed), cost, tuple(deleted)))
            else:
                empty.append(name)
    except (SpecError, TranslateError) as error:
        raise type(error)(f"units-file {path}: {error}") from None
    except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError) as error:
        raise SpecError(f"units-file {path} cannot be used: {getattr(error, 'strerror', None) or error}") from None
    if not units:
        raise SpecError(f"units-file {path} lists no units" + (" that remove an operator" if empty else ""))
    notes = [f"units-file: no operator needs the facts of unit {name}; it is left out" for name in empty]
    return units, notes
