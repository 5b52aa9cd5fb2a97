"""Window tables: JSON round trip, clear errors, and the build-window-table command."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conftest import AIR_CARGO, DOMAIN, REPO
from adversarial_translate.adversary.core.domain import read_domain
from adversarial_translate.adversary.windows.table import (
    TableEntry, TableError, WindowTable, from_json, load, save)
from adversarial_translate.adversary.windows.canonical import canonical_key, canonical_text, normalize

STATES = [{("at", ("c", "a"))}, {("in", ("c", "p"))}]
OPS = [("load", ("c", "p", "a"))]


def small_table(domain_json) -> WindowTable:
    window = normalize(STATES, OPS)
    entry = TableEntry(canonical_key(window), 3, "t1", canonical_text(window), window.as_json())
    return WindowTable(domain_json, {"window": 4}, [entry])


def build(*args, timeout=120):
    return subprocess.run([sys.executable, str(REPO / "build-window-table.py"), *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


def test_round_trip_and_match(tmp_path):
    domain = read_domain(DOMAIN)
    path = tmp_path / "t.json"
    save(small_table(domain.as_json()), path)
    table = load(path)
    assert table.compatibility(domain) is None
    renamed = normalize([{("at", ("c9", "b"))}, {("in", ("c9", "q"))}], [("load", ("c9", "q", "b"))])
    assert table.match(renamed).count == 3
    assert table.match(normalize(STATES[::-1], [("unload", ("c", "p", "a"))])) is None


def test_load_errors(tmp_path):
    domain = read_domain(DOMAIN)
    good = small_table(domain.as_json()).as_json()
    corrupt = tmp_path / "corrupt.json"
    corrupt.write_text('{"format": "adversarial')
    with pytest.raises(TableError, match="corrupt"):
        load(corrupt)
    with pytest.raises(TableError, match="schema version 0"):
        from_json({**good, "schema_version": 0})
    with pytest.raises(TableError, match="corrupt"):
        from_json({**good, "windows": [{"key": "x"}]})
    with pytest.raises(TableError, match="cannot read"):
        load(tmp_path / "missing.json")
    other = from_json({**good, "domain": {**good["domain"], "schema_hash": "0", "signature_hash": "0"}})
    with pytest.raises(TableError, match="schema hash"):
        other.compatibility(domain)


def test_build_from_derived_tasks(tmp_path):
    out = tmp_path / "table.json"
    run = build("--domain", DOMAIN, "--derive-from", AIR_CARGO / "p04.pddl", "--out", out,
                "--tasks", 12, "--jobs", 2, "--keep", 3, "--quiet")
    assert run.returncode == 0, run.stderr
    data = json.loads(out.read_text())
    assert data["schema_version"] == 1 and data["domain"]["name"] == "air-cargo"
    assert data["domain"]["schema_hash"] == read_domain(DOMAIN).schema_hash
    assert data["parameters"]["tasks"] == 12 and 1 <= len(data["windows"]) <= 3
    assert all(w["count"] >= 1 and w["first_task"].startswith("p04.pddl") for w in data["windows"])


def test_build_from_problem_files_with_threshold(tmp_path):
    out = tmp_path / "table.json"
    run = build("--domain", DOMAIN, "--problems", AIR_CARGO, "--out", out, "--threshold", 1, "--quiet")
    assert run.returncode == 0, run.stderr
    assert json.loads(out.read_text())["stats"]["tasks_used"] == 4


@pytest.mark.parametrize("args,code,message", [
    (["--problems", "EMPTY"], 31, "no usable training task"),
    (["--derive-from", "missing.pddl"], 31, "missing.pddl"),
    (["--derive-from", AIR_CARGO / "p02.pddl", "--tasks", "0"], 36, "must be >= 1"),
    (["--derive-from", "UNSOLVABLE"], 31, "unsolvable"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, args, code, message):
    empty = tmp_path / "empty"
    empty.mkdir()
    unsolvable = tmp_path / "unsolvable.pddl"
    unsolvable.write_text("(define (problem u) (:domain air-cargo) (:objects p - plane c - cargo a b - airport)"
                          " (:init (at c a)) (:goal (at c b)))")
    args = [str(empty) if a == "EMPTY" else str(unsolvable) if a == "UNSOLVABLE" else a for a in args]
    out = tmp_path / "table.json"
    run = build("--domain", DOMAIN, *args, "--out", out, "--quiet")
    assert run.returncode == code and message in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1 and "Traceback" not in run.stderr
    assert not out.exists()


def _broken_tables(tmp_path):
    good = json.loads((REPO / "src" / "translate" / "tables" / "air-cargo.json").read_text())
    tables = {}
    for name, change in [("four", lambda t: t["parameters"].update(window="four")),
                         ("zero", lambda t: t["parameters"].update(window=0)),
                         ("string-version", lambda t: t.update(schema_version="1")),
                         ("count", lambda t: t["windows"][0].update(count=0))]:
        table = json.loads(json.dumps(good))
        change(table)
        tables[name] = tmp_path / f"{name}.json"
        tables[name].write_text(json.dumps(table))
    tables["binary"] = tmp_path / "binary.json"
    tables["binary"].write_bytes(bytes(range(256)))
    return tables


def test_a_bad_table_is_refused_even_when_the_cut_answers(fast_downward, tmp_path):
    for name, path in _broken_tables(tmp_path).items():
        # k=3 on p06: a relaxed landmark of 3 operators answers before any table would be used
        run = fast_downward("--adversary", f"k=3,table={path}", DOMAIN, AIR_CARGO / "p06.pddl",
                            "--search", "astar(lmcut())")
        assert run.returncode == 36 and "Traceback" not in run.stderr, (name, run.stderr)
        assert len(run.stderr.strip().splitlines()) == 1, (name, run.stderr)
    other = REPO / "src" / "translate" / "tables" / "airport.json"
    run = fast_downward("--adversary", f"k=3,table={other}", DOMAIN, AIR_CARGO / "p06.pddl", "--search", "astar(lmcut())")
    assert run.returncode == 36 and "is for domain" in run.stderr


def test_a_corrupt_cached_table_is_rebuilt_with_a_note(tmp_path, monkeypatch):
    from adversarial_translate.adversary.core.budget import Budget
    from adversarial_translate.adversary.oracle.planner_config import from_text
    from adversarial_translate.adversary.windows.table_builder import BuildParameters
    from adversarial_translate.adversary.windows.table_lookup import cache_path, derived_table
    from conftest import translate

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    task, domain = translate(DOMAIN, AIR_CARGO / "p02.pddl"), read_domain(DOMAIN)
    params = BuildParameters(tasks=3, window=4, call_time=2.0, jobs=1)
    path = cache_path(domain, params, 2)
    path.parent.mkdir(parents=True)
    path.write_text(_broken_tables(tmp_path)["four"].read_text())
    table, notes = derived_table(task, domain, params, 2, from_text("astar(lmcut())"), None, Budget(60), print)
    assert any("ignored unusable cached table" in note for note in notes)
    assert load(path).window_size == 4  # replaced by the rebuilt one


def test_tables_nested_too_deeply_or_with_odd_attack_settings_are_corrupt(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 5000 + "]" * 5000)
    with pytest.raises(TableError, match="nested too deeply"):
        load(deep)
    good = json.loads((REPO / "src" / "translate" / "tables" / "air-cargo.json").read_text())
    for attack in ({"search": -1}, {"h": {"a": 1}}, {"search": "nosuch"}, ["astar"]):
        good["attack"] = attack
        with pytest.raises(TableError, match="attack"):
            from_json(good, "odd")


def _counts(table: WindowTable) -> dict[str, int]:
    return {entry.key: entry.count for entry in table.entries}


def test_a_build_cut_short_is_cached_and_the_next_attack_completes_the_same_table(tmp_path, monkeypatch):
    from adversarial_translate.adversary.core.budget import Budget
    from adversarial_translate.adversary.oracle.planner_config import from_text
    from adversarial_translate.adversary.windows.table_builder import BuildParameters, build_table
    from adversarial_translate.adversary.windows.table_lookup import cache_path, derived_table, is_complete
    from adversarial_translate.adversary.windows.training import derived_tasks
    from conftest import translate

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    task, domain = translate(DOMAIN, AIR_CARGO / "p04.pddl"), read_domain(DOMAIN)
    params = BuildParameters(tasks=6, window=4, call_time=5.0, jobs=1)
    planner = from_text("astar(lmcut())")
    tasks = derived_tasks(task, params.tasks, 2, params.seed, "target")
    whole = build_table(tasks, len(tasks), domain, params, planner, None, Budget(120))
    assert whole.stats["tasks_used"] == len(tasks) == 6 and is_complete(whole) and whole.entries

    path = cache_path(domain, params, 2)
    nothing, notes = derived_table(task, domain, params, 2, planner, None, Budget(120), print,
                                   build_time=lambda: (0.0, "no time"))
    assert not nothing.entries and not path.exists() and not is_complete(nothing)
    assert notes[0] == "no time" and "0 of 6 derived tasks" in notes[1]

    first = build_table(tasks[:2], len(tasks), domain, params, planner, None, Budget(120))  # as if cut short
    assert first.stats["tasks_used"] == 2 and not is_complete(first)
    path.parent.mkdir(parents=True)
    save(first, path)
    asked = []
    table, notes = derived_table(task, domain, params, 2, planner, None, Budget(120), print,
                                 build_time=lambda: asked.append(1) or (None, None))
    assert asked == [1] and is_complete(table) and table.stats["tasks_used"] == 6
    assert _counts(table) == _counts(whole) and table.stats["outcomes"] == whole.stats["outcomes"]
    assert _counts(load(path)) == _counts(whole) and table.source == f"cache:{path}"
    again, _ = derived_table(task, domain, params, 2, planner, None, Budget(120), print,
                             build_time=lambda: asked.append(2) or (None, None))
    assert asked == [1] and _counts(again) == _counts(whole)  # complete: no estimate, no build
