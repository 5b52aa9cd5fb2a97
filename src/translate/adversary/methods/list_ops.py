"""`list`: remove the operators the user names, e.g. ops=(load c1 p1 sfo)(fly p1 sfo jfk)."""

from __future__ import annotations

import re
from pathlib import Path

from ...errors import SpecError
from ..core.spec import Key, text_value
from ..core.method import AttackContext, AttackResult, Method, Removal, removals_of_units

_OPERATOR = re.compile(r"\(([^()]*)\)")


def normalize_name(text: str) -> str:
    """`( Load  c1 P1 sfo )` -> `(load c1 p1 sfo)`: PDDL names are case-insensitive."""
    return "(" + " ".join(text.strip().strip("()").lower().split()) + ")"


def parse_operator_names(text: str) -> list[str]:
    """Operator names in PDDL form, separated by anything outside the parentheses."""
    names = [normalize_name(match) for match in _OPERATOR.findall(text)]
    leftover = _OPERATOR.sub(" ", text).replace(";", " ").replace("|", " ").strip()
    if leftover and not leftover.startswith(";"):
        raise SpecError(f"cannot read operator names from {text!r} (write them as (load c1 p1 sfo))")
    return names


class ListMethod(Method):
    name = "list"
    summary = "remove the named operators"
    units = True
    keys = (
        Key("ops", text_value, None, "operators in PDDL form, e.g. (load c1 p1 sfo)(fly p1 sfo jfk)"),
        Key("ops-file", text_value, None, "file with one operator per line (a sas_plan works)"),
    )

    def attack(self, context: AttackContext) -> AttackResult:
        names = self._requested(context)
        index_by_name = {normalize_name(op.name): i for i, op in enumerate(context.task.operators)}
        unknown = [name for name in names if name not in index_by_name]
        if unknown:
            raise SpecError(f"unknown operator {unknown[0]} (not among the "
                            f"{len(index_by_name)} grounded operators)")
        if not context.model.is_plain:
            return self._listed_units(context, [index_by_name[name] for name in dict.fromkeys(names)])
        result = AttackResult()
        for name in dict.fromkeys(names):
            if len(result.removals) == context.k:
                result.notes.append(f"{len(names)} operators named, k={context.k} removed")
                break
            index = index_by_name[name]
            result.removals.append(Removal(index, context.task.operators[index].name, reason="listed"))
        return result

    @staticmethod
    def _listed_units(context: AttackContext, operators: list[int]) -> AttackResult:
        """Under a threat model: each named operator goes with its cheapest unit, in the order named,
        while the budget lasts; an operator outside the surface is an input error."""
        model, names = context.model, [op.name for op in context.task.operators]
        chosen: list[int] = []
        for op in operators:
            units = sorted(model.by_operator.get(op, ()), key=lambda u: (model.costs[u], u))
            if not units:
                raise SpecError(f"operator {names[op]} is outside the surface")
            if any(u in chosen for u in units):
                continue
            if model.cost_of(chosen) + model.costs[units[0]] > model.budget:
                break
            chosen.append(units[0])
        result = AttackResult(removals=removals_of_units(context, chosen, "listed"), units=chosen)
        if len(chosen) < len(operators):
            result.notes.append(f"{len(operators)} operators named, {len(chosen)} units removed within the budget")
        return result

    @staticmethod
    def _requested(context: AttackContext) -> list[str]:
        text = context.spec.options.get("ops")
        path = context.spec.options.get("ops-file")
        if bool(text) == bool(path):
            raise SpecError("method list needs exactly one of ops= or ops-file=")
        if path:
            try:
                lines = Path(path).read_text().splitlines()
            except OSError as error:
                raise SpecError(f"cannot read ops-file {path}: {error.strerror or error}") from None
            except UnicodeDecodeError:
                raise SpecError(f"ops-file {path} is not a text file of operator names") from None
            text = " ".join(line for line in lines if not line.strip().startswith(";"))
        return parse_operator_names(text)
