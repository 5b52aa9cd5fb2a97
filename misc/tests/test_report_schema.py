"""The report's JSON Schema: itself valid, in step with the code, and strict enough to reject a broken report."""

from __future__ import annotations

import copy
from typing import Any

import pytest

from adversarial_translate.adversary.attack import ONLINE
from adversarial_translate.adversary.online.keys import THREATS
from adversarial_translate.adversary.online.loop import EXIT_CODE_NAMES
from jsonschema import Draft202012Validator, ValidationError

from adversarial_translate.adversary.attack import parse
from adversarial_translate.adversary.core.method import AttackResult, Removal
from adversarial_translate.adversary.core.attack_report import SCHEMA_VERSION, build_report, load_schema
from adversarial_translate.adversary.methods import METHODS
from adversarial_translate.adversary.oracle import fd_search
from adversarial_translate.adversary.windows.search_heuristics import HEURISTICS
from adversarial_translate.adversary.windows.task_search import ALGORITHMS
from conftest import REPORT_VALIDATOR, check_report


def list_report() -> dict[str, Any]:
    spec = parse("k=2,method=list,ops=(load c1 p1 sfo)")
    result = AttackResult(removals=[Removal(3, "(load c1 p1 sfo)", reason="listed")], notes=["a note"])
    return build_report(spec, result, 40, 39, 0.25)


def exact_report() -> dict[str, Any]:
    """An exact method's report as outcome_report shapes it: a timed-out run with an unknown upper bound."""
    report = list_report() | {"method": "exact", "spec": "k=2,method=exact"}
    report.update({"optimum": 18.0, "unsolvable": False, "proved": False, "lower_bound": 18.0, "upper_bound": None,
                   "evidence": {"plans_collected": 2, "planner_calls": 3, "checks": [
                       {"removed": [], "status": "solved", "cost": 17.0, "by": "fd"},
                       {"removed": [3, 9], "status": "solved", "cost": 17.0, "by": "fd (probe, bound 18)"},
                       {"removed": [3], "status": "timeout", "cost": None, "by": "fd"}]}})
    return report


validate = REPORT_VALIDATOR.validate  # the synthetic reports below are not counted in the summary line


def test_the_shipped_schema_is_a_valid_draft_2020_12_schema() -> None:
    schema = load_schema()
    Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"


def test_reports_carry_the_schema_version_and_the_old_keys() -> None:
    report = list_report()
    validate(report)
    assert report["schema_version"] == SCHEMA_VERSION == load_schema()["properties"]["schema_version"]["const"]
    assert report["removed"] == ["(load c1 p1 sfo)"] and report["removals"][0]["reason"] == "listed"
    assert {"spec", "method", "k", "seed", "operators_before", "operators_after", "base_cost",
            "attacked_unsolvable", "timed_out", "adversary_time_s", "notes", "fd_version", "version"} <= set(report)


def test_the_schema_names_what_the_code_can_write() -> None:
    """Enumerations in the schema follow the code's constants: a new method or status must be added there."""
    properties = load_schema()["properties"]
    definitions = load_schema()["$defs"]
    assert set(properties["method"]["enum"]) == set(METHODS) | {ONLINE}
    assert set(properties["online"]["properties"]["threat"]["enum"]) == set(THREATS)
    assert set(properties["online"]["properties"]["ending"]["enum"]) == set(EXIT_CODE_NAMES)
    assert tuple(properties["search"]["enum"]) == ALGORITHMS
    assert tuple(properties["h"]["enum"]) == HEURISTICS
    assert set(definitions["planner_status"]["enum"]) == set(fd_search.STATUSES)


def test_unknown_top_level_keys_are_allowed_known_ones_are_typed() -> None:
    validate(list_report() | {"a_future_key": {"anything": [1, 2]}})
    validate(exact_report())
    with pytest.raises(ValidationError):
        validate(list_report() | {"matches": "two"})  # a window key, typed for every method


def _broken(mutate) -> dict[str, Any]:
    report = copy.deepcopy(exact_report())
    mutate(report)
    return report


@pytest.mark.parametrize("mutate", [
    lambda r: r.update(removed="(load c1 p1 sfo)"),  # not a list
    lambda r: r.update(removed=["load c1 p1 sfo"]),  # not a PDDL operator name
    lambda r: r.pop("timed_out"),
    lambda r: r.update(timed_out="no"),
    lambda r: r.update(base_cost="17"),
    lambda r: r.update(schema_version=2),
    lambda r: r.pop("schema_version"),
    lambda r: r["removals"][0].pop("reason"),
    lambda r: r["removals"][0].update(makes_unsolvable=None),
    lambda r: r["removals"][0].update(extra="not in a removal"),
    lambda r: r.update(method="no-such-method"),
    lambda r: r.pop("optimum"),  # required of the exact methods
    lambda r: r.update(unsolvable=True),  # then the optimum must be null
    lambda r: r.update(lower_bound="infinite"),
    lambda r: r["evidence"]["checks"][0].update(status="maybe"),
    lambda r: r["evidence"]["checks"][0].update(by="guess"),
], ids=["removed-not-a-list", "removed-bad-name", "no-timed_out", "timed_out-string", "base_cost-string",
        "other-version", "no-version", "removal-without-reason", "removal-null-flag", "removal-extra-key",
        "unknown-method", "exact-without-optimum", "unsolvable-with-optimum", "bad-bound", "bad-status", "bad-by"])
def test_the_schema_rejects_a_broken_report(mutate) -> None:
    validate(exact_report())  # the unbroken report passes, so the rejection is the mutation's doing
    with pytest.raises(ValidationError):
        validate(_broken(mutate))


def test_window_and_landmark_reports_are_checked_by_their_cut() -> None:
    certificate = {"landmark": ["(load c3 p1 phx)"], "hmax_infinite": True,
                   "unreachable_goal_facts": ["Atom at(c3, jfk)"]}
    window = list_report() | {"method": "window", "cut": "landmark", "table": None, "matches": 0,
                              "relaxed_plans": 4, "certificate": certificate}
    validate(window)
    with pytest.raises(ValidationError):
        validate(window | {"certificate": None})  # a certified cut has its certificate
    with pytest.raises(ValidationError):
        validate(window | {"cut": "none"})  # the window search names its table, search and heuristic
    landmark = list_report() | {"method": "landmark", "relaxed_plans": 4, "unsolvable": True, "proved": True,
                                "optimum": None, "certificate": certificate}
    validate(landmark)
    with pytest.raises(ValidationError):
        validate(landmark | {"fill": {"method": "random-plan", "removed": 1}})  # fill without planner figures


def test_check_report_fails_a_broken_report_and_returns_a_good_one() -> None:
    """The helper every test goes through: it must not pass a report silently."""
    report = exact_report()
    assert check_report(report) is report
    with pytest.raises(ValidationError, match="is not of type 'array'"):
        check_report(report | {"removed": "(load c1 p1 sfo)"})
