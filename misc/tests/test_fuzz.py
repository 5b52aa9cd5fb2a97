"""The fuzzer in CI: a few hundred seeded cases through the real entry points, no violation allowed.

Also that the fuzzer can fail: an entry point planted with each kind of misbehaviour, run through
the same runner and checks, is caught; and that a case id alone rebuilds its case.
"""

from __future__ import annotations

import io
import json
import os
import sys
import time
from pathlib import Path

import pytest

from adversarial_translate.translation import translate
from conftest import REPO

sys.path.insert(0, str(REPO / "misc"))
from fuzz import cases, execute, invariants, runner  # noqa: E402
from fuzz.cases import Case  # noqa: E402

CI_SEED, CI_CASES = 20260, 300


def test_ci_run_has_no_violations(tmp_path):
    """300 cases of every family in well under a minute; each violation keeps a reproducer."""
    started = time.monotonic()
    summary = runner.run([f"{CI_SEED}-{i}" for i in range(CI_CASES)], tmp_path)
    data = summary.as_json()
    assert set(data["by_family"]) == set(runner.FAMILIES), data["by_family"]
    assert data["subprocess_cases"] > 0 and data["unsolvable_claims"]["confirmed"] > 0
    assert len(data["exit_codes"]) >= 4  # successes, input errors, bad values, unsolvable tasks
    report = "\n".join(
        f"{r['id']} {sorted({v['kind'] for v in r['violations']})}: {r['violations'][0]['detail'][:150]}\n"
        f"    {tmp_path}/repro/{r['id']}/cmd.sh   ({r['command'][:200]})" for r in summary.records)
    assert not summary.records, f"{len(summary.records)} violating cases:\n{report}"
    assert time.monotonic() - started < 120


def test_a_case_id_rebuilds_its_case():
    for index in range(200):
        first, again = runner.make_case(f"5-{index}"), runner.make_case(f"5-{index}")
        assert (first.argv, first.files, first.expect, first.subprocess) == \
               (again.argv, again.files, again.expect, again.subprocess)
    assert runner.make_case("5-1").argv != runner.make_case("6-1").argv or \
        runner.make_case("5-1").files != runner.make_case("6-1").files
    with pytest.raises(ValueError):
        cases.parse_id("5-x")


def planted_main(argv: list[str]) -> None:
    """An entry point that misbehaves as argv[0] says, in the run directory (the cwd)."""
    how = argv[0]
    if how == "traceback":
        raise KeyError("planted")
    if how == "two-lines":
        print("error: first\nerror: second", file=sys.stderr)
        sys.exit(36)
    if how == "bad-code":
        print("planted: error: a code FD does not document", file=sys.stderr)
        sys.exit(2)
    if how == "clobber":
        Path("output.sas").write_text("begin_version\n3\n")  # half a task, then fail
        print("planted: error: failed after writing", file=sys.stderr)
        sys.exit(31)
    if how == "temporary":
        Path(".output.sas.abc123.tmp").write_text("begin_version\n")
        sys.exit(0)
    if how == "malformed":
        Path("adversary.json").write_text('{"schema_version": 1,')
        sys.exit(0)
    if how == "hang":
        time.sleep(30)
    if how == "false-unsolvable":
        Path("output.sas").write_text(os.environ["PLANTED_SAS"])
        Path("adversary.json").write_text(json.dumps({"attacked_unsolvable": True}))
        sys.exit(0)
    sys.exit(0)  # "accept": runs whatever it is given


@pytest.fixture
def planted(monkeypatch, tmp_path):
    """Run a planted behaviour through the runner; returns the violation kinds found."""
    monkeypatch.setitem(cases.ENTRY, "translator", f"{__name__}:planted_main")
    text = io.StringIO()
    translate(cases.AIR_CARGO / "domain.pddl", cases.AIR_CARGO / "p02.pddl").output(text)
    monkeypatch.setenv("PLANTED_SAS", text.getvalue())

    def run(how: str, expect: int | None = None, timeout: float = 20.0) -> set[str]:
        case = Case(f"0-{how}", "planted", "translator", [how], {}, {"output.sas": "sas", "adversary.json": "report"},
                    [how], expect, timeout=timeout)
        outcome, _ = runner.run_case(case, tmp_path)
        return {v["kind"] for v in outcome.violations}
    return run


@pytest.mark.parametrize("how, expect, kinds", [
    ("traceback", None, {"traceback", "exit-code", "error-lines"}),
    ("two-lines", None, {"error-lines"}),
    ("bad-code", None, {"exit-code"}),
    ("clobber", None, {"clobbered", "malformed-output"}),
    ("temporary", None, {"partial-file"}),
    ("malformed", None, {"malformed-output"}),
    ("false-unsolvable", None, {"false-unsolvable", "malformed-output"}),  # the report is a stub
    ("accept", 36, {"accepted-invalid"}),
    ("two-lines", 31, {"error-lines", "wrong-code"}),
])
def test_planted_violations_are_caught(planted, how, expect, kinds):
    assert planted(how, expect) == kinds


def test_a_hang_is_caught_and_killed(planted):
    started = time.monotonic()
    assert planted("hang", timeout=1.0) == {"hang"}
    assert time.monotonic() - started < 10


def test_a_good_run_passes(planted):
    assert planted("accept") == set()


def test_fd_log_lines_are_not_error_lines(tmp_path):
    result = execute.Result(31, "", "INFO     Running translator.\nWarning: odd PDDL\nError: cannot parse\n", 0.1)
    case = Case("0-0", "x", "translator", [], {}, {}, [], None)
    assert invariants.error_lines(result) == ["Error: cannot parse"]
    assert not invariants.check(case, result, tmp_path, {}).violations
