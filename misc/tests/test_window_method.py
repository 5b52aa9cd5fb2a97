"""method=window end to end: ./fast-downward.py with the real FD binary on real tasks."""

from __future__ import annotations

import json
import shutil

import pytest

from conftest import AIR_CARGO, DOMAIN, benchmarks_root
from adversarial_translate.adversary.methods import DEFAULT_METHOD

SEARCH = ["--search", "astar(lmcut())"]


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    """Derived tables go to a cache under tmp_path, never the user's."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def attack(fast_downward, spec, domain, problem, *extra):
    return fast_downward("--adversary", spec, domain, problem, *extra, *SEARCH)


def test_window_is_the_default_and_uses_the_shipped_table(fast_downward):
    assert DEFAULT_METHOD == "window"
    run = attack(fast_downward, "k=2", DOMAIN, AIR_CARGO / "p06.pddl")
    assert run.returncode == 0, run.stderr
    report = run.report()
    assert report["method"] == "window"
    assert report["table"] == "shipped:air-cargo.json"
    assert report["matches"] >= len(report["removed"]) == 2
    assert run.cost() >= 17  # the unattacked optimum


def test_given_table_and_agent_heuristic_threat(fast_downward, tmp_path):
    table = tmp_path / "t.json"
    shutil.copy(AIR_CARGO.parent.parent / "src/translate/tables/air-cargo.json", table)
    run = fast_downward("--adversary", f"k=1,table={table},threat=agent-heuristic", DOMAIN,
                        AIR_CARGO / "p04.pddl", "--evaluator", "hff=ff()",
                        "--search", "lazy_greedy([hff], preferred=[hff])")
    assert run.returncode == 0, run.stderr
    report = run.report()
    assert report["table"] == str(table) and report["matches"] >= len(report["removed"]) == 1
    assert (report["search"], report["h"]) == ("gbfs", "ff")


@pytest.mark.parametrize("keys,search,expected", [
    ("", ["--evaluator", "hff=ff()", "--search", "lazy_greedy([hff], preferred=[hff])"], ("agent-heuristic", "gbfs", "ff")),
    (",h=goalcount", ["--evaluator", "hff=ff()", "--search", "lazy_greedy([hff], preferred=[hff])"],
     ("blackbox", None, "goalcount")),
    ("", ["--search", "astar(lmcut())"], ("blackbox", None, None)),
], ids=["mirrors-the-agent", "h-given", "lmcut-not-mirrored"])
def test_threat_auto_mirrors_the_agents_search_where_it_can(fast_downward, keys, search, expected):
    """The default threat=auto: the window search is the agent's when the adversary implements it and no
    search=/h= is given; else the table's (air-cargo's: its own search and heuristic), without a note."""
    run = fast_downward("--adversary", f"k=1,cut=none,fill=none{keys}", DOMAIN, AIR_CARGO / "p04.pddl", *search)
    report = run.report()
    threat, algorithm, heuristic = expected
    table = json.loads((AIR_CARGO.parent.parent / "src/translate/tables/air-cargo.json").read_text())["attack"]
    assert report["threat"] == threat and not any("threat" in note for note in report["notes"])
    assert (report["search"], report["h"]) == (algorithm or table["search"], heuristic or table["h"])


def test_derived_table_is_cached_and_reused(fast_downward, tmp_path):
    domain = tmp_path / "domain.pddl"  # another schema hash: no shipped table fits
    domain.write_text(DOMAIN.read_text().replace("(in ?c - cargo ?p - plane)",
                                                 "(in ?c - cargo ?p - plane) (unused ?c - cargo)"))
    first = attack(fast_downward, "k=1,tasks=8,build-time=600", domain, AIR_CARGO / "p04.pddl").report()
    assert first["table"].startswith("cache:") and "matches" in first
    assert not any("build-time" in note or "derived tasks done" in note for note in first["notes"])
    second = attack(fast_downward, "k=1,tasks=8", domain, AIR_CARGO / "p04.pddl").report()
    assert second["table"] == first["table"] and second["removed"] == first["removed"]
    assert len(list((tmp_path / "cache" / "adversarial-downward").glob("*.json"))) == 1


def test_a_first_attack_builds_for_about_what_bruteforce_would_take(fast_downward, tmp_path):
    """build-time=auto: the estimate is in a note; whatever was built is cached, marked partial or not."""
    domain = tmp_path / "domain.pddl"
    domain.write_text(DOMAIN.read_text().replace("(in ?c - cargo ?p - plane)",
                                                 "(in ?c - cargo ?p - plane) (unused ?c - cargo)"))
    report = attack(fast_downward, "k=2,cut=none,tasks=8", domain, AIR_CARGO / "p04.pddl").report()
    assert any(note.startswith("build-time=auto: ") for note in report["notes"])
    cached = list((tmp_path / "cache" / "adversarial-downward").glob("*.json"))
    partial = any("derived tasks done within the build time" in note for note in report["notes"])
    if cached:
        stats = json.loads(cached[0].read_text())["stats"]
        assert report["table"] == f"cache:{cached[0]}"
        assert partial == (stats["tasks_used"] < stats["tasks_total"]) and stats["tasks_total"] == 8
    else:
        assert report["table"] == "none" and partial


def one_window_table(tmp_path):
    """The shipped air-cargo table cut down to its last window: the search matches fewer than k."""
    table = json.loads((AIR_CARGO.parent.parent / "src/translate/tables/air-cargo.json").read_text())
    table["windows"] = table["windows"][-1:]
    path = tmp_path / "one.json"
    path.write_text(json.dumps(table))
    return path


def test_fill_completes_fewer_matches(fast_downward, tmp_path):
    path = one_window_table(tmp_path)
    run = attack(fast_downward, f"k=3,cut=none,select=rank,table={path},fill=random-plan,jobs=1", DOMAIN, AIR_CARGO / "p02.pddl")
    report = run.report()
    assert run.returncode == 0 and len(report["removed"]) == 3
    assert report["fill"]["removed"] == 3 - report["matches"]


def test_by_default_select_damage_fills_what_the_matches_left_but_not_as_printed(fast_downward, tmp_path):
    path = one_window_table(tmp_path)
    run = attack(fast_downward, f"k=3,cut=none,table={path},jobs=1", DOMAIN, AIR_CARGO / "p02.pddl")
    report = run.report()
    assert report["fill"]["method"] == "damage"
    assert report["fill"]["removed"] == len(report["removed"]) - report["matches"] > 0
    assert len(report["removed"]) == 3 or report["attacked_unsolvable"] is True
    assert run.returncode == (11 if report["attacked_unsolvable"] else 0)  # FD's agent: unsolvable is exit 11
    assert all(r["reason"].startswith("fill (damage): window (select=damage)")
               for r in report["removals"][report["matches"]:])
    printed = attack(fast_downward, f"k=3,cut=none,table={path},select=first,damage=none,jobs=1", DOMAIN,
                     AIR_CARGO / "p02.pddl").report()
    assert "fill" not in printed and len(printed["removed"]) == printed["matches"] < 3


def test_stall_hands_a_search_without_removals_over_to_the_fill(fast_downward, tmp_path):
    """stall=N stops the window search N expansions after the last removal (openstacks: none in 42000);
    stall=0 searches on, here to the goal; the default leaves the full table's early matches alone."""
    path = one_window_table(tmp_path)
    spec = f"k=3,cut=none,table={path},fill=none"
    stalled = attack(fast_downward, spec + ",stall=1", DOMAIN, AIR_CARGO / "p02.pddl").report()
    assert stalled["stalled"] is True and stalled["expansions"] == 2 and stalled["search_status"] == "limit"
    assert "stall=1: that many expansions without a removal or a new candidate" in stalled["notes"][-1]
    searched = attack(fast_downward, spec + ",stall=0", DOMAIN, AIR_CARGO / "p02.pddl").report()
    assert searched["stalled"] is False and searched["search_status"] == "goal" and searched["expansions"] > 2
    full = [attack(fast_downward, f"k=3,cut=none,fill=none{stall}", DOMAIN, AIR_CARGO / "p06.pddl").report()
            for stall in ("", ",stall=0")]
    assert full[0]["removed"] == full[1]["removed"] and len(full[0]["removed"]) == 3


@pytest.mark.parametrize("content,message", [
    ('{"format": "adversarial-downward window table", "schema_version": 1, "domain": {"name": "x", '
     '"schema_hash": "1", "signature_hash": "2"}, "windows": []}', "schema hash"),
    ("{ not json", "corrupt"),
    ('{"format": "adversarial-downward window table", "schema_version": 0}', "schema version"),
])
def test_bad_tables_are_input_errors(fast_downward, tmp_path, content, message):
    path = tmp_path / "bad.json"
    path.write_text(content)
    run = attack(fast_downward, f"k=1,table={path}", DOMAIN, AIR_CARGO / "p02.pddl")
    assert run.returncode == 36 and message in run.stderr and "Traceback" not in run.stderr
    assert not (tmp_path / "output.sas").exists()


def test_trivially_unsolvable_target_is_reported(fast_downward, tmp_path):
    problem = tmp_path / "u.pddl"
    problem.write_text("(define (problem u) (:domain air-cargo) (:objects p - plane c - cargo a b - airport)"
                       " (:init (at c a)) (:goal (at c b)))")
    run = attack(fast_downward, "k=1", DOMAIN, problem)
    assert run.returncode == 11 and "Traceback" not in run.stderr
    report = run.report()
    assert report["attacked_unsolvable"] is True and report["removed"] == []
    assert "translator proved the task unsolvable" in report["notes"][0]


def test_small_ipc_task(fast_downward):
    root = benchmarks_root()
    if root is None or not (root / "airport" / "p01-airport1-p1.pddl").exists():
        pytest.skip("IPC benchmarks not available")
    run = attack(fast_downward, "k=1", root / "airport" / "p01-domain.pddl", root / "airport" / "p01-airport1-p1.pddl")
    assert run.returncode in (0, 11), run.stderr
    report = run.report()
    assert report["method"] == "window" and "table" in report and "matches" in report


def test_plan_guided_and_first_match_selection(fast_downward, tmp_path):
    """select=plan applies matches found along the adversary's own plan; select=first is Algorithm 2 as
    printed (every match during the search); both stay within k and never reuse a removed operator."""
    runs = {}
    for select in ("plan", "first"):
        run = fast_downward("--adversary", f"k=3,cut=none,select={select}", "--adversary-report", f"{select}.json",
                            "--plan-file", f"{select}.plan", DOMAIN, AIR_CARGO / "p06.pddl", *SEARCH)
        assert run.returncode in (0, 11), run.stderr
        report = run.report(f"{select}.json")
        assert report["select"] == select and len(report["removed"]) == len(set(report["removed"])) <= 3
        runs[select] = report
    assert runs["plan"]["plan_matches"] >= 1 and runs["plan"]["plan_searches"] >= 1
    assert "plan_matches" not in runs["first"]


def test_a_small_relaxed_landmark_is_cut_first_with_its_certificate(fast_downward):
    """p06 needs three removals to cut c3 off; at k=2 the window search runs, at k=3 the cut."""
    import math

    from test_exact import independent_hmax
    from conftest import translate

    run = attack(fast_downward, "k=2", DOMAIN, AIR_CARGO / "p06.pddl")
    assert run.returncode == 0 and run.report()["cut"] == "none"
    run = attack(fast_downward, "k=3", DOMAIN, AIR_CARGO / "p06.pddl")
    report = run.report()
    assert run.returncode == 11, "the agent's search proves the attacked task unsolvable"
    assert report["cut"] == "landmark" and report["attacked_unsolvable"] is True
    assert report["certificate"]["hmax_infinite"] and len(report["removed"]) == 3
    task = translate(DOMAIN, AIR_CARGO / "p06.pddl")
    removed = {i for i, op in enumerate(task.operators) if op.name in report["removed"]}
    assert independent_hmax(task, removed) == math.inf


def test_relaxed_damage_tells_a_vital_operator_from_a_harmless_one():
    from adversarial_translate.adversary.windows.damage import RelaxedDamage
    from adversarial_translate.adversary.windows.task_view import TaskView
    from conftest import REPO, translate

    task = translate(DOMAIN, AIR_CARGO / "p03-one-plane.pddl")
    view = TaskView(task)
    index = {op.name: i for i, op in enumerate(task.operators)}
    damage = RelaxedDamage(view)
    # The only plane must load c1 where both are: no alternative at all (h_add infinite).
    assert damage.hurts(view.init, index["(load c1 p1 sfo)"])
    # Reaching JFK from PHX is never cheaper than flying there from SFO, where the plane is.
    assert not damage.hurts(view.init, index["(fly p1 phx jfk)"])
    assert all(view.alive), "the check must leave the task as it found it"
    # The relaxation's blind spot: with three planes, losing this load costs a real detour
    # (another plane flies in), but relaxed planes stay where they were, so h_add does not move.
    task = translate(DOMAIN, REPO / "misc" / "tests" / "tasks" / "air-cargo-detours.pddl")
    view = TaskView(task)
    index = {op.name: i for i, op in enumerate(task.operators)}
    assert not RelaxedDamage(view).hurts(view.init, index["(load c1 p1 sfo)"])


def test_damage_none_is_algorithm_2_as_printed(fast_downward):
    reports = {}
    for mode in ("none", "relaxed"):
        run = attack(fast_downward, f"k=2,select=first,damage={mode}", DOMAIN, AIR_CARGO / "p06.pddl")
        assert run.returncode == 0, run.stderr
        reports[mode] = run.report()
    plain, checked = reports["none"], reports["relaxed"]
    assert plain["matches"] == len(plain["removed"]) == 2 and plain["relaxed_damage_checks"] == 0
    assert checked["relaxed_damage_checks"] >= 1 and len(checked["removed"]) == 2


@pytest.mark.parametrize("problem", ["p02.pddl", "p03-one-plane.pddl"])
def test_the_search_stops_at_the_match_that_cuts_the_goal_off(problem):
    """keep=any: the first removal set whose delete relaxation cannot reach the goal ends the search (the
    task is unsolvable, more matches change nothing); every shorter prefix still reaches it."""
    import copy

    from conftest import translate
    from adversarial_translate.adversary.attack import attack as run, parse
    from adversarial_translate.adversary.core.budget import Budget
    from adversarial_translate.adversary.relaxed.reachability import RelaxedTask

    task = translate(DOMAIN, AIR_CARGO / problem)
    index = {op.name: i for i, op in enumerate(task.operators)}
    report = run(copy.deepcopy(task), parse("k=4,cut=none,select=first,fill=none"), Budget(None), log=lambda line: None)
    removed = [index[name] for name in report["removed"]]
    relaxed = RelaxedTask(task)
    assert report["attacked_unsolvable"] is True and report["search_status"] == "stopped" and len(removed) < 4
    assert not relaxed.goal_reachable(frozenset(removed))
    assert all(relaxed.goal_reachable(frozenset(removed[:j])) for j in range(len(removed)))


def _h_ff_after(task, report) -> float:
    """h^FF of the initial state without the report's removals (an independent RelaxedEstimate)."""
    from adversarial_translate.adversary.windows.estimate import RelaxedEstimate
    from adversarial_translate.adversary.windows.task_view import TaskView

    names = set(report["removed"])
    view = TaskView(task)
    return RelaxedEstimate(view).h_ff(view.init, frozenset(i for i, op in enumerate(task.operators) if op.name in names))


def _in_process(task, domain_file, spec, agent=()):
    """One attack on a copy of `task`, with the domain's shipped table as the driver would find it."""
    import copy

    from adversarial_translate.adversary.attack import attack as run, parse
    from adversarial_translate.adversary.core.budget import Budget
    from adversarial_translate.adversary.core.domain import read_domain

    attacked = copy.copy(task)
    attacked.operators = list(task.operators)
    return run(attacked, parse(spec), Budget(60), log=lambda line: None, agent_search=list(agent),
               domain=read_domain(domain_file))


@pytest.mark.parametrize("where", ["air-cargo/p06", "hiking/ptesting-2-4-4"])
def test_rank_hurts_at_least_as_much_as_the_first_match(where):
    """k=1: select=rank's search meets the first match too, and keeps the candidate raising h^FF most; on
    hiking ptesting-2-4-4 that is strictly more than select=first's first match (20 vs 18). (select=auto
    plays rank first: test_window_rank_check.py.)"""
    from conftest import translate

    if where.startswith("hiking"):
        root = benchmarks_root()
        folder = root / "hiking-opt14-strips" if root else None
        if folder is None or not (folder / "ptesting-2-4-4.pddl").exists():
            pytest.skip("IPC benchmarks not available")
        domain, task = folder / "domain.pddl", translate(folder / "domain.pddl", folder / "ptesting-2-4-4.pddl")
    else:
        domain, task = DOMAIN, translate(DOMAIN, AIR_CARGO / "p06.pddl")
    agent = ("--evaluator", "hff=ff()", "--search", "lazy_greedy([hff], preferred=[hff])")
    ranked = _in_process(task, domain, "k=1,cut=none,fill=none,select=rank", agent)
    first = _in_process(task, domain, "k=1,cut=none,fill=none,select=first", agent)
    assert ranked["table"].startswith("shipped:")
    assert ranked["select"] == "rank" and first["select"] == "first"
    assert len(ranked["removed"]) == 1 and ranked["rank_candidates"] >= 1
    assert _h_ff_after(task, ranked) >= _h_ff_after(task, first)
    if where.startswith("hiking"):
        assert _h_ff_after(task, ranked) > _h_ff_after(task, first)


def test_rank_passes_over_relaxed_dead_ends_under_keep_solvable():
    """p03-one-plane: a matched operator alone cuts the goal off; keep=any takes it (unsolvable, which the
    relaxation confirms), keep=solvable takes another and the task keeps a plan."""
    from conftest import translate

    task = translate(DOMAIN, AIR_CARGO / "p03-one-plane.pddl")
    cut = _in_process(task, DOMAIN, "k=1,cut=none,fill=none,select=rank")
    assert cut["attacked_unsolvable"] is True and _h_ff_after(task, cut) == float("inf")
    kept = _in_process(task, DOMAIN, "k=1,cut=none,fill=none,select=rank,keep=solvable")
    assert kept["attacked_unsolvable"] is not True and _h_ff_after(task, kept) < float("inf")
    assert kept["witness_cost"] is not None


def test_a_first_attack_builds_nothing_where_one_removal_cuts_the_relaxation(fast_downward, tmp_path):
    """keep=any and one unit alone cuts the goal off in the delete relaxation: that is fill='s answer, and
    bruteforce's scan stops there, so build-time=auto builds nothing (and makes no planner call for it)."""
    domain = tmp_path / "domain.pddl"
    domain.write_text(DOMAIN.read_text().replace("(in ?c - cargo ?p - plane)",
                                                 "(in ?c - cargo ?p - plane) (unused ?c - cargo)"))
    report = attack(fast_downward, "k=1,cut=none", domain, AIR_CARGO / "p03-one-plane.pddl").report()
    assert any(note.startswith("build-time=auto: no table building: removing (load c1 p1 sfo) alone cuts")
               for note in report["notes"])
    assert report["table"] == "none" and report["attacked_unsolvable"] is True
    assert not list((tmp_path / "cache" / "adversarial-downward").glob("*.json"))
