"""The planning session (oracle/session.py): re-plans that h^2 answers without a search."""

from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.oracle.fd_search import SOLVED, UNSOLVABLE
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.oracle.session import PlanningSession
from adversarial_translate.adversary.relaxed.dead_ends import H2_PROOF


def test_with_h2_a_set_that_leaves_no_plan_is_answered_without_a_search(translated):
    task = translated("p02.pddl")
    loads_c1 = frozenset(i for i, op in enumerate(task.operators) if op.name.startswith("(load c1 "))
    one_load = frozenset([min(loads_c1)])
    session = PlanningSession(task, from_text("astar(lmcut())"), None, Budget(None), jobs=1)
    try:
        dead, alive = session.plan_many([loads_c1, one_load], h2=True)
        assert dead.status == UNSOLVABLE and dead.message == H2_PROOF
        assert session.oracle.stats.calls == 1 and session.h2_dead_ends == 1  # only the live set searched
        assert alive.status == SOLVED and not one_load & set(alive.plan)
        assert session.plan_many([loads_c1])[0].message != H2_PROOF  # without h2: FD's search proves it
        assert session.oracle.stats.calls == 2 and session.report()["planner_h2_dead_ends"] == 1
    finally:
        session.close()
