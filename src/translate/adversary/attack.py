"""Run one attack on an in-memory SAS task and remove what it chose."""

from __future__ import annotations

import time
from typing import Any, Callable

from fast_downward.translate.sas_tasks import SASTask

from .core.budget import Budget
from .core.domain import DomainInfo
from .methods import DEFAULT_METHOD, METHOD_NAMES, method_class, method_keys
from .core.method import AttackContext
from .core.attack_report import build_report
from .core.spec import AdversarySpec, parse_spec


def parse(text: str) -> AdversarySpec:
    """Parse and validate a SPEC against the known methods (raises SpecError)."""
    return parse_spec(text, METHOD_NAMES, method_keys, DEFAULT_METHOD)


def remove_operators(task: SASTask, indices: list[int]) -> None:
    """Drop operators from the task in place (FD accepts any operator subset, even none)."""
    removed = set(indices)
    task.operators = [op for i, op in enumerate(task.operators) if i not in removed]


def attack(task: SASTask, spec: AdversarySpec, budget: Budget, log: Callable[[str], None] = print,
           agent_search: list[str] | None = None, domain: DomainInfo | None = None) -> dict[str, Any]:
    """Attack `task` in place; returns the report."""
    start = time.monotonic()
    before = len(task.operators)
    method = method_class(spec.method)()
    context = AttackContext(task, spec, budget, log=log, agent_search=agent_search or [], domain=domain)
    result = method.attack(context)
    if spec.k > before:
        result.notes.append(f"k={spec.k} exceeds the {before} grounded operators")
    remove_operators(task, result.indices)
    return build_report(spec, result, before, len(task.operators), time.monotonic() - start)
