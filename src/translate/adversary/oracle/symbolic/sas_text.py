"""The parts of FD's SAS text (output.sas, version 3) that a search needs, read without FD."""

from __future__ import annotations

from dataclasses import dataclass, field


class Unsupported(Exception):
    """A task feature this search does not handle (axioms, conditional effects)."""


@dataclass
class Operator:
    name: str
    pre: list[tuple[int, int]]  # (variable, value) that must hold: prevail and effect preconditions
    eff: list[tuple[int, int]]  # (variable, new value)
    cost: int


@dataclass
class Task:
    ranges: list[int]
    mutexes: list[list[tuple[int, int]]]
    init: list[int]
    goal: list[tuple[int, int]]
    operators: list[Operator] = field(default_factory=list)


def read(text: str) -> Task:
    """The task in `text`; Unsupported for axioms or conditional effects; ValueError if malformed."""
    lines = iter(text.split("\n"))
    def word() -> str:
        return next(lines).strip()
    def expect(tag: str) -> None:
        got = word()
        if got != tag:
            raise ValueError(f"expected {tag}, read {got!r}")
    def pairs(count: int) -> list[tuple[int, int]]:
        return [tuple(int(x) for x in word().split()) for _ in range(count)]  # type: ignore[misc]
    expect("begin_version"); word(); expect("end_version")
    expect("begin_metric"); metric = int(word()); expect("end_metric")
    ranges = []
    for _ in range(int(word())):
        expect("begin_variable"); word()
        if int(word()) != -1:
            raise Unsupported("derived variables (axioms)")
        size = int(word())
        for _ in range(size):
            word()
        expect("end_variable")
        ranges.append(size)
    mutexes = []
    for _ in range(int(word())):
        expect("begin_mutex_group")
        mutexes.append(pairs(int(word())))
        expect("end_mutex_group")
    expect("begin_state"); init = [int(word()) for _ in ranges]; expect("end_state")
    expect("begin_goal"); goal = pairs(int(word())); expect("end_goal")
    task = Task(ranges, mutexes, init, goal)
    for _ in range(int(word())):
        expect("begin_operator")
        name = word()
        pre = pairs(int(word()))
        eff = []
        for _ in range(int(word())):
            numbers = [int(x) for x in word().split()]
            if numbers[0] != 0:
                raise Unsupported(f"conditional effects (operator {name})")
            var, old, new = numbers[1:4]
            if old != -1:
                pre.append((var, old))
            eff.append((var, new))
        cost = int(word())
        expect("end_operator")
        task.operators.append(Operator(name, pre, eff, cost if metric else 1))
    if int(word()) != 0:
        raise Unsupported("axioms")
    return task
