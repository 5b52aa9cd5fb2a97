"""Run one attack on an in-memory SAS task and remove what it chose."""

from __future__ import annotations

import time
from typing import Any, Callable

from fast_downward.translate.sas_tasks import SASTask

from ..errors import SpecError
from . import threat_model
from .core.attack_report import build_report
from .core.budget import Budget
from .core.domain import DomainInfo
from .core.method import AttackContext
from .core.spec import AdversarySpec, parse_spec, split_pairs
from .static_facts import PddlFiles
from .methods import DEFAULT_METHOD, METHOD_NAMES, method_class, method_keys
from .witness import keep_solvable, witness_budget, witness_reserve


ONLINE = "online"  # the method name of mode=online in SPECs and reports


def parse(text: str) -> AdversarySpec:
    """Parse and validate a SPEC against the known methods, or the online keys (raises SpecError)."""
    pairs = dict(split_pairs(text))
    if pairs.get("mode") == ONLINE:
        if "method" in pairs:
            raise SpecError("method= does not apply to mode=online (the online adversary is one strategy; "
                            "threat= says what it knows)")
        from .online.keys import ONLINE_KEYS
        return parse_spec(text, (ONLINE,), lambda name: (*threat_model.THREAT_KEYS, *ONLINE_KEYS), ONLINE)
    return parse_spec(text, METHOD_NAMES, lambda name: (*threat_model.THREAT_KEYS, *method_keys(name)),
                      DEFAULT_METHOD)


def remove_operators(task: SASTask, indices: list[int]) -> None:
    """Drop operators from the task in place (FD accepts any operator subset, even none)."""
    removed = set(indices)
    task.operators = [op for i, op in enumerate(task.operators) if i not in removed]


def attack(task: SASTask, spec: AdversarySpec, budget: Budget, log: Callable[[str], None] = print,
           agent_search: list[str] | None = None, domain: DomainInfo | None = None,
           pddl: PddlFiles | None = None) -> dict[str, Any]:
    """Attack `task` in place (a Stackelberg task first becomes its follower's task); returns the report.
    `pddl` (domain and problem files) is where unit=fact finds the static facts FD compiled away."""
    start = time.monotonic()
    model = threat_model.build(task, spec, pddl)
    before = len(task.operators)
    method = method_class(spec.method)()
    if not model.is_plain and not method.units:
        raise SpecError(f"method {spec.method} does not take surface=, units-file=, keep=solvable or "
                        f"Stackelberg tasks yet; methods that do: "
                        f"{', '.join(n for n in METHOD_NAMES if method_class(n).units)}")
    context = AttackContext(task, spec, budget, log=log, agent_search=agent_search or [], domain=domain, model=model)
    # keep=solvable: the witness search after the method gets its own share of the budget
    reserve = witness_reserve(budget) if model.keep_solvable else 0.0
    with budget.holding_back(reserve):
        result = method.attack(context)
    result.notes[:0] = model.notes
    if model.is_plain and spec.k > before:
        result.notes.append(f"k={spec.k} exceeds the {before} grounded operators")
    names = [op.name for op in task.operators]
    # the witness search may undo removals: the units reported are those left after it
    witness = keep_solvable(context, result, witness_budget(budget, reserve)) if model.keep_solvable else {}
    extra = {**({} if model.is_plain else model.report(result.units or [], names)), **witness}
    remove_operators(task, result.indices)
    return build_report(spec, result, before, len(task.operators), time.monotonic() - start, extra)
