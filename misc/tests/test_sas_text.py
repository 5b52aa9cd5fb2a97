import io

from adversarial_translate.adversary.attack import remove_operators
from adversarial_translate.adversary.oracle.render import SASText


def test_render_equals_translator_output(translated):
    task = translated("p04.pddl")
    text = SASText(task)
    full = io.StringIO()
    task.output(full)
    assert text.render() == full.getvalue()


def test_render_without_operators_equals_task_with_them_removed(translated):
    import copy
    task = copy.copy(translated("p04.pddl"))
    removed = {0, 5, len(task.operators) - 1}
    expected_text = SASText(task).render(removed)
    remove_operators(task, sorted(removed))
    stream = io.StringIO()
    task.output(stream)
    assert expected_text == stream.getvalue()


def test_render_from_another_initial_state_changes_only_the_state_section(translated):
    task = translated("p04.pddl")
    text = SASText(task)
    assert text.render(initial=task.init.values) == text.render()
    other = list(task.init.values)
    other[0] = (other[0] + 1) % task.variables.ranges[0]
    rendered = text.render({1}, initial=other)
    section = rendered.split("begin_state\n")[1].split("end_state\n")[0].split()
    assert list(map(int, section)) == other
    assert rendered.replace("begin_state\n" + "".join(f"{v}\n" for v in other), "") == \
        text.render({1}).replace("begin_state\n" + "".join(f"{v}\n" for v in task.init.values), "")
