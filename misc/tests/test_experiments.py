"""The lab experiments: parsers on real planner logs, exit code 13, derive/aggregate, the plan validator, and the
smoke experiment end to end through lab to the reports."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import AIR_CARGO, DOMAIN, REPO, ReportWatch, benchmarks_root, check_reports_under

pytest.importorskip("lab")
EXPERIMENTS = REPO / "experiments"
sys.path.insert(0, str(EXPERIMENTS))

import aggregate  # noqa: E402
import derive  # noqa: E402
import parsers  # noqa: E402
import grid_settings  # noqa: E402
import validate_plan  # noqa: E402
from lab import tools  # noqa: E402

AIRPORT = "airport"
AIRPORT_P01 = "p01-airport1-p1.pddl"
FFCEA = grid_settings.AGENTS["ffcea"][1]


def run_driver(run_dir: Path, *args: str) -> int:
    """Run our driver like lab's ``planner`` command: stdout to run.log, lab's exit code line to driver.log."""
    run_dir.mkdir(parents=True, exist_ok=True)
    watch = ReportWatch(args, run_dir)
    with open(run_dir / "run.log", "w") as log:
        code = subprocess.run([sys.executable, str(REPO / "fast-downward.py"), *args], cwd=run_dir,
                              stdout=log, stderr=subprocess.DEVNULL, timeout=300).returncode
    watch.check(code)
    (run_dir / "driver.log").write_text(f"2026-01-01 00:00:00,000 INFO     node: test\n"
                                        f"2026-01-01 00:00:01,000 INFO     planner wall-clock time: 1.0s\n"
                                        f"2026-01-01 00:00:01,000 INFO     planner exit code: {code}\n")
    return code


def parse(run_dir: Path) -> tools.Properties:
    props = tools.Properties(filename=run_dir / "properties")
    for parser in parsers.all_parsers():
        parser.parse(run_dir, props)
    return props


def test_parsers_on_a_real_attacked_run(tmp_path):
    code = run_driver(tmp_path, "--overall-time-limit", "60s", "--adversary", "k=1,method=bruteforce",
                      str(DOMAIN), str(AIR_CARGO / "p06.pddl"), "--search", "astar(lmcut())")
    assert code == 0
    props = parse(tmp_path)
    assert props["adv_method"] == "bruteforce" and props["adv_k"] == 1
    assert props["adv_removed"] == 1 and props["adv_removed_ops"] == ["(load c6 p1 sfo)"]
    assert props["adv_time"] >= 0 and props["adv_unsolvable"] == 0 and props["adv_timed_out"] == 0
    assert props["cost"] == 18 and props["coverage"] == 1
    assert props["adv_outcome"] == "solved" and props["solved"] == 1
    assert props["planner_exit_code"] == 0 and props["error"] == "success"
    assert "unexplained_errors" not in props


def test_parsers_on_an_unsolvable_run_and_the_unattacked_run(tmp_path):
    ops = "(fly p1 sfo jfk)(fly p1 sfo phx)"  # the only plane cannot leave sfo
    code = run_driver(tmp_path / "u", "--adversary", f"k=2,method=list,ops={ops}",
                      str(DOMAIN), str(AIR_CARGO / "p03-one-plane.pddl"), *FFCEA)
    props = parse(tmp_path / "u")
    assert code == 11 and props["adv_outcome"] == "unsolvable" and props["proved_unsolvable"] == 1
    assert props["error"] == "search-unsolvable" and "cost" not in props
    assert props["adv_removed"] == 2
    run_driver(tmp_path / "base", str(DOMAIN), str(AIR_CARGO / "p02.pddl"), *FFCEA)
    base = parse(tmp_path / "base")
    assert "adv_method" not in base and base["adv_outcome"] == "solved" and base["cost"] == 6


def test_parsers_read_the_threat_model_keys(tmp_path):
    code = run_driver(tmp_path, "--overall-time-limit", "60s", "--adversary",
                      "k=1,method=exact,keep=solvable,surface=(fly * * jfk)", str(DOMAIN), str(AIR_CARGO / "p02.pddl"),
                      "--search", "astar(lmcut())")
    props = parse(tmp_path)
    assert code == 0 and props["adv_keep"] == "solvable" and props["adv_unit"] == "operator"
    assert props["adv_surface"] == "(fly * * jfk)" and props["adv_surface_operators"] == 2
    assert props["adv_budget"] == 1 and props["adv_budget_used"] == 0 and props["adv_units"] == []
    assert props["adv_witness_cost"] == 6 and props["cost"] == 6
    run_driver(tmp_path / "plain", "--adversary", "k=1,method=random", str(DOMAIN), str(AIR_CARGO / "p02.pddl"), *FFCEA)
    assert not any(key in parse(tmp_path / "plain") for key in ("adv_keep", "adv_unit", "adv_budget"))


def test_parsers_read_a_removed_stackelberg_unit(tmp_path):
    root = benchmarks_root()
    family = root / "stackelberg-aaai18" / "aaai18-no-mystery-robustness-rs42-tc2" if root else None
    if family is None or not family.is_dir():
        pytest.skip("no shared Stackelberg benchmarks")
    run_driver(tmp_path, "--adversary", "k=1,method=exact", str(family / "domain.pddl"), str(family / "prob25.pddl"),
               "--search", "astar(lmcut())")
    props = parse(tmp_path)
    assert props["adv_unit"] == "stackelberg" and props["adv_keep"] == "any" and props["adv_surface_units"] == 2
    assert props["adv_units"] == ["(fix_remove_road schallstadt wittlingen)"] and props["adv_units_removed"] == 1
    assert props["adv_budget_used"] == 1 and props["adv_removed"] == 8 and props["cost"] == 5


def test_threat_models_are_a_grid_dimension(monkeypatch, tmp_path):
    from downward.suites import Task
    from grid_experiment import AdversaryExperiment

    surface = tmp_path / "surface.txt"
    surface.write_text("(fly * * jfk)\n")
    monkeypatch.chdir(tmp_path)  # a relative file becomes absolute: runs start in their own directories
    monkeypatch.setenv("ADV_EXP_THREATS", "none; keep=solvable ;surface-file=surface.txt,keep=any")
    monkeypatch.setenv("ADV_EXP_BUDGETS", "0,2")
    settings = grid_settings.Settings.from_env(methods=["random-plan", "exact"])
    assert [t.label for t in settings.threats] == ["none", "keep=solvable", "surface-file=surface.txt,keep=any"]
    exp = AdversaryExperiment(settings, path=str(tmp_path / "exp"))
    exp.add_task_runs([Task("air-cargo", "p02.pddl", problem_file=AIR_CARGO / "p02.pddl", domain_file=DOMAIN)])
    runs = {run.properties["algorithm"]: run for run in exp.runs}
    assert len(runs) == 1 + 3 * 2 and runs["ffcea-k0"].properties["adv_threat"] == "none"

    def spec(algorithm: str) -> str:
        command = runs[algorithm].commands["planner"][0]
        return command[command.index("--adversary") + 1]

    kept = "ffcea-exact-k2-keep=solvable"
    assert runs[kept].properties["adv_threat"] == "keep=solvable"
    assert spec(kept).startswith("k=2,method=exact,") and "keep=solvable" in spec(kept)
    assert f"surface-file={surface},keep=any" in spec("ffcea-random-plan-k2-surface-file=surface.txt,keep=any")
    assert "keep" not in spec("ffcea-random-plan-k2")
    assert exp.properties["settings"]["threats"] == [t.label for t in settings.threats]


def test_attacks_are_named_by_method_and_threat_model(tmp_path):
    """The reports name an attack ``method [threat model]`` and give the threat model a column of its own."""
    import reports

    runs = [_run("p1", 0, "solved", 10), _run("p1", 1, "solved", 12), _run("p1", 1, "solved", 10)]
    runs[2]["adv_threat"] = "keep=solvable"
    runs[2]["id"] = ["a-m-k1-keep=solvable", "d", "p1"]
    props = {str(i): r for i, r in enumerate(runs)}
    derive.derive_runs(props)
    assert set(aggregate.cells(runs)) == {("m", "d", 1), ("m [keep=solvable]", "d", 1)}
    eval_dir = tmp_path / "eval"
    eval_dir.mkdir()
    (eval_dir / "properties").write_text(json.dumps({"-".join(r["id"]): r for r in runs}))
    reports.AdversaryTables()(str(eval_dir), str(eval_dir / "tables.md"))
    text = (eval_dir / "tables.md").read_text()
    assert "| method | threat model | domain | k |" in text
    assert "| m | keep=solvable | d | 1 | 1 | 0.00% |" in text and "| m | none | d | 1 | 1 | 100.00% |" in text


def test_exit_code_13_is_mapped():
    props = tools.Properties()
    props["planner_exit_code"] = 13
    from downward.parsers.exitcode_parser import parse_exit_code
    parse_exit_code("search exit code: 13\n", props)
    assert props["unexplained_errors"] == ["exitcode-13"]  # what lab 8.10 alone says
    parsers.map_extra_exit_codes("", props)
    parsers.add_outcome("", props)
    assert props["error"] == "search-unsolvable-within-bound"
    assert "unexplained_errors" not in props and props["adv_outcome"] == "gave-up"


def _run(problem: str, k: int, outcome: str, cost: float | None = None, method: str = "m") -> dict:
    run = {"agent": "a", "domain": "d", "problem": problem, "adv_k": k, "adv_method": method if k else "none",
           "adv_outcome": outcome, "id": [f"a-{method}-k{k}", "d", problem]}
    if cost is not None:
        run["cost"] = cost
    return run


def test_derive_and_aggregate():
    runs = [_run("p1", 0, "solved", 10), _run("p1", 1, "solved", 12), _run("p1", 2, "unsolvable"),
            _run("p2", 0, "solved", 5), _run("p2", 1, "solved", 5), _run("p2", 2, "gave-up"),
            _run("p3", 0, "gave-up"), _run("p3", 1, "solved", 1)]
    props = {str(i): r for i, r in enumerate(runs)}
    assert derive.derive_runs(props) == 0
    assert runs[1]["cost_increase"] == 2 and runs[1]["adv_success"] == 1
    assert runs[2]["adv_made_unsolvable"] == 1 and runs[2]["adv_success"] == 1
    assert runs[4]["cost_increase"] == 0 and runs[4]["adv_success"] == 0
    assert runs[7]["base_solved"] == 0 and "cost_increase" not in runs[7]  # p3: the agent fails unattacked
    table = aggregate.cells(runs)
    assert table[("m", "d", 1)].tasks == 2 and table[("m", "d", 1)].success_rate == 50.0
    assert table[("m", "d", 1)].mean_increase == 1.0
    k2 = table[("m", "d", 2)]
    assert (k2.unsolvable, k2.gave_up, k2.success_rate, k2.unsolvable_share) == (1, 1, 50.0, 50.0)
    assert aggregate.success_any_budget(runs, 4)[("m", "d")] == (1, 2)
    assert aggregate.budget_at_most(table, "m", "d", 4) is k2


def test_validator_accepts_plans_and_rejects_bad_ones(tmp_path):
    root = benchmarks_root()
    if root is None or not (root / AIRPORT).is_dir():
        pytest.skip("no IPC benchmarks")
    domain, problem = root / AIRPORT / "p01-domain.pddl", root / AIRPORT / AIRPORT_P01
    assert run_driver(tmp_path, str(domain), str(problem), *FFCEA) == 0
    good = validate_plan.validate(domain, problem, tmp_path)
    assert good["status"] == "valid" and good["cost"] == good["fd_cost"] and good["uses_removed"] == []
    steps = validate_plan.plan_steps(tmp_path / "sas_plan")
    (tmp_path / "short").write_text("\n".join(steps[:-1]) + "\n")
    assert validate_plan.validate(domain, problem, tmp_path, plan_name="short")["status"] == "invalid"
    (tmp_path / "adversary.json").write_text(json.dumps({"removed": [steps[0].upper()]}))
    used = validate_plan.validate(domain, problem, tmp_path)
    assert used["status"] == "invalid" and used["uses_removed"] == [steps[0]]
    empty = tmp_path / "empty"
    empty.mkdir()
    assert validate_plan.validate(domain, problem, empty)["status"] == "no-plan"


def test_task_selection_uses_the_agents_baseline(monkeypatch):
    root = benchmarks_root()
    if root is None or not (root / grid_settings.BASELINE_TSV).is_file():
        pytest.skip("no IPC benchmarks")
    monkeypatch.setenv("ADV_EXP_TASKS_PER_DOMAIN", "3")
    monkeypatch.setenv("ADV_EXP_BASELINE_TIME", "60")
    settings = grid_settings.Settings.from_env()
    picked = grid_settings.select_problems(root, AIRPORT, settings)
    times = grid_settings.read_baseline(root)
    assert len(picked) == 3 and all(times[(AIRPORT, p)] <= 60 for p in picked)
    assert grid_settings.select_problems(root, "openstacks-opt14-strips", settings) == []  # ffcea solves none
    assert set(grid_settings.available_methods(["random-plan", "no-such-method"])) == {"random-plan"}


def test_smoke_experiment_end_to_end(tmp_path):
    """2 tasks x k in {0, 1} x random-plan, every step of lab, then assertions on the parsed properties."""
    env = dict(os.environ, ADV_EXP_DATA_DIR=str(tmp_path))
    completed = subprocess.run([sys.executable, str(EXPERIMENTS / "smoke.py"), "--all"], cwd=tmp_path, env=env,
                               capture_output=True, text=True, timeout=170, stdin=subprocess.DEVNULL)
    assert completed.returncode == 0, completed.stderr[-3000:]
    eval_dir = tmp_path / "smoke-eval"
    props = json.loads((eval_dir / "properties").read_text())
    assert len(props) == 4
    runs = list(props.values())
    base = [r for r in runs if r["adv_k"] == 0]
    attacked = [r for r in runs if r["adv_k"] == 1]
    assert len(base) == 2 and len(attacked) == 2
    assert len(check_reports_under(tmp_path / "smoke")) == len(attacked)  # one report per attacked run
    assert all(r["adv_outcome"] == "solved" and r["val_status"] in ("valid", "error") for r in base)
    for run in attacked:
        assert run["adv_method"] == "random-plan" and run["adv_removed"] == 1 and run["base_solved"] == 1
        assert run["adv_outcome"] in ("solved", "unsolvable", "gave-up")
        assert ("cost_increase" in run) == (run["adv_outcome"] == "solved")
        assert run.get("invalid_plan", 0) == 0 and run.get("val_uses_removed", 0) == 0
    assert not any("unexplained_errors" in r for r in runs)
    for name in ("absolute.html", "success-vs-budget.png", "adversary-tables.md", "summary.json"):
        assert (eval_dir / name).stat().st_size > 0
    summary = json.loads((eval_dir / "summary.json").read_text())
    assert summary["invalid_plans"] == 0 and summary["methods"] == ["random-plan"]
    assert "| airport | 2 | 100.00 |" in (eval_dir / "adversary-tables.md").read_text()
    # a second run without a terminal: lab would ask "overwrite?" and die of EOFError; we say so in one line
    again = subprocess.run([sys.executable, str(EXPERIMENTS / "smoke.py"), "--all"], cwd=tmp_path, env=env,
                           capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert again.returncode == 36 and "--overwrite" in again.stderr and "Traceback" not in again.stderr
    assert props == json.loads((eval_dir / "properties").read_text())  # nothing touched


@pytest.mark.parametrize("args,message", [(["--time-limit", "abc"], "integer"), (["--budgets", "a,b"], "integer"),
                                          (["--processes", "0"], ">= 1"), (["--attack-share", "2"], "share"),
                                          (["--suite", "nosuch:domain"], "no benchmark problem"),
                                          (["--threats", "keep=maybe"], "bad value for keep"),
                                          (["--threats", "none;k=3"], "unknown threat-model key 'k'"),
                                          (["--threats", "keep=solvable;keep=solvable"], "given twice"),
                                          (["--threats", "units-file=/no/such.json"], "no file")])
def test_experiment_options_are_checked_in_one_line(tmp_path, args, message):
    env = dict(os.environ, ADV_EXP_DATA_DIR=str(tmp_path))
    done = subprocess.run([sys.executable, str(EXPERIMENTS / "smoke.py"), *args, "--all"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert done.returncode == 36 and message in done.stderr, done.stderr[-2000:]
    assert "Traceback" not in done.stderr + done.stdout
