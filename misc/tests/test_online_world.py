"""The world the online agent acts in: FD's plans, applied by World, reach the goal."""

from adversarial_translate.adversary.oracle.fd_search import Oracle
from adversarial_translate.adversary.oracle.planner_config import from_text
from adversarial_translate.adversary.core.budget import Budget
from adversarial_translate.adversary.online.world import World


def test_fd_plans_are_applicable_and_reach_the_goal_from_init_and_from_a_later_state(translated):
    task = translated("p04.pddl")
    world = World(task)
    oracle = Oracle(task, from_text("astar(lmcut())"), Budget(None), jobs=1)
    try:
        plan = oracle.solve().plan
        state = world.initial
        for op in plan:
            assert world.applicable(op, state)
            state = world.apply(op, state)
        assert world.is_goal(state) and not world.is_goal(world.initial)
        middle = world.walk(world.initial, plan[:3])[-1]
        rest = oracle.solve(initial=middle)  # re-planning from where the agent stands
        assert rest.solved and rest.cost <= len(plan) - 3
        assert world.is_goal(world.walk(middle, rest.plan)[-1])
    finally:
        oracle.close()


def test_an_operator_whose_precondition_fails_is_not_applicable(translated):
    task = translated("p02.pddl")
    world = World(task)
    inapplicable = [op for op in range(len(task.operators)) if not world.applicable(op, world.initial)]
    assert inapplicable and len(inapplicable) < len(task.operators)
