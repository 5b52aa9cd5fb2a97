"""select=auto on a plain task (methods/window_rank_check.py): select=rank's removals checked by a re-plan
of the predicted plan, select=damage where they did not raise its cost."""

from __future__ import annotations

from conftest import AIR_CARGO, DOMAIN, translate
from test_window_damage import attacked_optimum

from adversarial_translate.adversary.methods.window_rank_check import CHECK_S

LMCUT = "planner=astar(lmcut())"


def test_rank_removals_that_raise_the_predicted_cost_are_kept():
    """p02 k=2: rank's two removals raise the optimal cost from 6 to 8; the check says so and rank stays."""
    task = translate(DOMAIN, AIR_CARGO / "p02.pddl")
    report, cost = attacked_optimum(task, f"k=2,cut=none,{LMCUT}")
    check = report["rank_check"]
    assert report["select"] == "rank" and check.pop("seconds") == CHECK_S
    assert check == {"planner": "astar(lmcut())", "base": 6, "attacked": 8, "planned_attacked": True}
    assert cost == 8 and report["base_cost"] == 6


def test_where_rank_leaves_the_cost_as_it_was_damage_attacks_instead():
    """p06 k=1: rank's match leaves the optimal plan at 17 (the unattacked optimal plan avoids it, so no
    re-plan is needed to know); select=damage, played instead, reaches 18, as select=damage does alone,
    and select=rank alone stays at 17."""
    task = translate(DOMAIN, AIR_CARGO / "p06.pddl")
    report, cost = attacked_optimum(task, f"k=1,cut=none,{LMCUT}")
    assert report["select"] == "damage" and report["rank_check"]["attacked"] == report["rank_check"]["base"] == 17
    assert report["rank_check"]["planned_attacked"] is False
    assert any("select=damage attacked instead" in note for note in report["notes"])
    assert report["removals"][0]["reason"].startswith("window (select=damage)")
    _, damage = attacked_optimum(task, f"k=1,cut=none,select=damage,{LMCUT}")
    _, rank = attacked_optimum(task, f"k=1,cut=none,select=rank,{LMCUT}")
    assert cost == damage == 18 and rank == 17


def test_an_explicit_select_is_not_checked():
    task = translate(DOMAIN, AIR_CARGO / "p06.pddl")
    report, _ = attacked_optimum(task, f"k=1,cut=none,select=rank,{LMCUT}")
    assert report["select"] == "rank" and "rank_check" not in report


def test_a_check_whose_plans_run_out_of_check_time_leaves_rank_standing():
    """check-time=0.01: lmcut needs about 0.4 s for p06's optimal plan, so FD's max_time ends the check's first
    plan (gave-up, not unsolvable) and rank's 17 stands, as select=rank's does."""
    task = translate(DOMAIN, AIR_CARGO / "p06.pddl")
    report, cost = attacked_optimum(task, f"k=1,cut=none,check-time=0.01,{LMCUT}")
    assert report["select"] == "rank" and cost == 17
    assert report["rank_check"] == {"planner": "astar(lmcut())", "seconds": 0.01, "base": "gave-up",
                                    "attacked": "not planned", "planned_attacked": False}
