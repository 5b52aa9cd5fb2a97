"""The relaxed first look: an infinite h^FF is a dead end FD's search confirms; removals are undone."""

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.windows.estimate import RelaxedEstimate
from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.windows.task_view import TaskView
from conftest import REPO, translate

TASKS = REPO / "misc" / "tests" / "tasks"


def test_relaxed_dead_ends_are_unsolvable_and_the_view_is_restored():
    task = translate(TASKS / "roads-domain.pddl", TASKS / "roads.pddl")
    names = [op.name for op in task.operators]
    into_e = frozenset(i for i, name in enumerate(names) if name.endswith(" e)"))
    estimate = RelaxedEstimate(TaskView(task))
    initial = tuple(task.init.values)
    assert 0 < estimate.h_ff(initial, frozenset()) < float("inf")
    assert estimate.h_ff(initial, into_e) == float("inf")
    assert all(estimate.view.alive)
    oracle = Oracle(task, from_text("astar(blind())"), Budget(None), jobs=1)
    try:
        assert oracle.solve(into_e).unsolvable
        for op in into_e:  # one road left into e: the estimate is finite, and there is a plan
            assert estimate.h_ff(initial, into_e - {op}) < float("inf") and oracle.solve(into_e - {op}).solved
    finally:
        oracle.close()
