"""The collector's tuning for large tasks: off while FD's translator runs, back as it was after; commands
collect young objects less often."""

from __future__ import annotations

import gc

import pytest

from adversarial_translate import gc_tuning, translation
from adversarial_translate.errors import TranslateError
from adversarial_translate.translation import translate
from conftest import AIR_CARGO, DOMAIN


@pytest.fixture
def collector_state():
    """Whatever a test does to the collector is undone after it."""
    enabled, threshold = gc.isenabled(), gc.get_threshold()
    yield
    gc.set_threshold(*threshold)
    (gc.enable if enabled else gc.disable)()


@pytest.mark.parametrize("enabled", [True, False])
def test_translation_runs_with_the_collector_off_and_leaves_it_as_it_was(monkeypatch, collector_state, enabled):
    seen = []
    real = translation.pddl_to_sas

    def spying(task):
        seen.append(gc.isenabled())
        return real(task)

    monkeypatch.setattr(translation, "pddl_to_sas", spying)
    (gc.enable if enabled else gc.disable)()
    task = translate(DOMAIN, AIR_CARGO / "p02.pddl")
    assert task.operators and seen == [False]
    assert gc.isenabled() is enabled


def test_a_failed_translation_turns_the_collector_back_on(tmp_path, collector_state):
    gc.enable()
    empty = tmp_path / "empty.pddl"
    empty.write_text("")
    with pytest.raises(TranslateError):
        translate(DOMAIN, empty)
    assert gc.isenabled()


def test_commands_collect_young_objects_less_often_and_older_ones_as_before(collector_state):
    gc.set_threshold(700, 10, 10)
    gc_tuning.collect_less_often()
    assert gc.get_threshold() == (gc_tuning.COLLECT_EVERY, 10, 10)
