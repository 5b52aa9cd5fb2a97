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
