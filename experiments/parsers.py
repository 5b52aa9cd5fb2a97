"""lab parsers: FD's own (exit code, translator, search, planner), exit code 13, our adversary report and log,
the run's outcome class and the plan validation.

Attributes added here: ``adv_method``, ``adv_k``, ``adv_seed``, ``adv_removed`` (count), ``adv_removed_ops``,
``adv_time``, ``adv_unsolvable`` (the adversary's own planner found the attacked task unsolvable: 0/1),
``adv_timed_out``, ``adv_base_cost``, ``adv_fallback``, ``adv_outcome`` (solved, unsolvable, gave-up, error),
``solved``, ``proved_unsolvable``, ``gave_up``, ``val_status``, ``val_cost``, ``val_reason``,
``val_uses_removed``, ``invalid_plan``. ``cost_increase`` needs the k=0 run and is added by ``derive.py``.
Threat-model keys of the report (only when the run has some): ``adv_unit``, ``adv_keep``, ``adv_budget``,
``adv_budget_used``, ``adv_surface`` (patterns or file), ``adv_surface_units``, ``adv_surface_operators``,
``adv_units`` (names of the removed units), ``adv_units_removed``, ``adv_witness_cost``.

``frontier_parsers`` read the runs of ``stackelberg.py`` (``robustness-curve``): ``frontier_complete``,
``frontier`` (``[budget, optimal cost or None]`` per Pareto point), ``frontier_size``, ``frontier_time`` (the
curve's wall clock, translation included; lab's if it wrote none), ``curve_wall_time`` and ``curve_cpu_time``
(lab's, which polls once a second), ``curve_exit_code``, ``curve_limit_hit`` (lab's CPU or wall-clock limit),
``base_cost``, ``planner_calls``, ``adv_unit``, ``adv_surface_units``, ``frontier_open_because``,
``frontier_status`` (complete, incomplete, timeout, error) and ``coverage`` (complete within the time limit).

``planner_parsers`` read the runs of ``planner_robustness.py``: FD's parsers and the outcome on FD runs, the
validation on all, and for external planners (static ``planner_kind`` external) ``planner_exit_code``,
``cost`` (the validator's), ``planner_time`` (CPU time, from ``run_external.py``), ``coverage``,
``unsolvable``, ``error`` and the outcome.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from downward.parsers.exitcode_parser import ExitcodeParser
from downward.parsers.planner_parser import PlannerParser
from downward.parsers.single_search_parser import SingleSearchParser
from downward.parsers.translator_parser import TranslatorParser
from lab.experiment import STATIC_RUN_PROPERTIES_FILENAME
from lab.parser import Parser

import grid_settings


def map_extra_exit_codes(content: str, props: dict) -> None:
    """Name the exit codes lab 8.10 does not know (13) and drop the "unexplained" flag it gave them."""
    code = props.get("planner_exit_code")
    name = grid_settings.EXTRA_EXIT_CODES.get(code)
    if name is None:
        return
    unknown = f"exitcode-{code}"
    props["error"] = name
    errors = [e for e in props.get("unexplained_errors", []) if e != unknown]
    if errors:
        props["unexplained_errors"] = errors
    else:
        props.pop("unexplained_errors", None)


def add_outcome(content: str, props: dict) -> None:
    """Outcome class of the agent's run: solved, unsolvable (proved: exit 10/11), gave-up, error."""
    code = props.get("planner_exit_code")
    outcome = grid_settings.OUTCOME_CLASSES.get(code, "error") if code is not None else "error"
    if outcome == "solved" and props.get("cost") is None:
        outcome = "gave-up" if code else "error"
    set_outcome(props, outcome)


def set_outcome(props: dict, outcome: str) -> None:
    """``adv_outcome`` and its 0/1 attributes ``solved``, ``proved_unsolvable``, ``gave_up``."""
    props["adv_outcome"] = outcome
    props["solved"] = int(outcome == "solved")
    props["proved_unsolvable"] = int(outcome == "unsolvable")
    props["gave_up"] = int(outcome == "gave-up")


def _json(content: str, props: dict, name: str) -> dict | None:
    """The JSON object in *content*; None if the file is absent or empty, or (an unexplained error) not JSON."""
    if not content.strip():
        return None
    try:
        data = json.loads(content)
    except ValueError:
        data = None
    if not isinstance(data, dict):
        props.add_unexplained_error(f"{name} is not a JSON object")
        return None
    return data


def parse_adversary_report(content: str, props: dict) -> None:
    """The JSON report ``adversary.json`` (absent for k=0 runs, which run FD's driver unattacked)."""
    report = _json(content, props, "adversary.json")
    if report is None:
        return
    props["adv_method"] = report.get("method")
    props["adv_k"] = report.get("k")
    props["adv_seed"] = report.get("seed")
    props["adv_removed_ops"] = list(report.get("removed", []))
    props["adv_removed"] = len(props["adv_removed_ops"])
    props["adv_time"] = report.get("adversary_time_s")
    unsolvable = report.get("attacked_unsolvable")
    if unsolvable is not None:
        props["adv_unsolvable"] = int(bool(unsolvable))
    props["adv_timed_out"] = int(bool(report.get("timed_out")))
    if report.get("base_cost") is not None:
        props["adv_base_cost"] = report["base_cost"]
    props["adv_fallback"] = int(bool(report.get("planner_fallback_used")))
    add_threat_keys(report, props)
    add_online_keys(report, props)


def add_online_keys(report: dict, props: dict) -> None:
    """mode=online: the method is `online-<threat>`, and how the execution went."""
    online = report.get("online")
    if report.get("mode") != "online" or not isinstance(online, dict):
        return
    props["adv_method"] = f"online-{online.get('threat')}"
    for key in ("ending", "executed_cost", "replans", "adversary_seconds", "agent_seconds",
                "adversary_seconds_per_step", "attack_succeeded"):
        props[f"adv_online_{key}"] = online.get(key)
    props["adv_online_interventions"] = len(online.get("interventions", []))


def add_threat_keys(report: dict, props: dict) -> None:
    """The report's threat-model keys (absent without threat-model keys: the plain model)."""
    if "unit" not in report:
        return
    props["adv_unit"] = report["unit"]
    props["adv_keep"] = report.get("keep")
    props["adv_budget"] = report.get("budget")
    props["adv_budget_used"] = report.get("budget_used")
    surface = report.get("surface") or {}
    if surface.get("patterns") is not None:
        props["adv_surface"] = surface["patterns"]
    props["adv_surface_units"] = surface.get("units")
    props["adv_surface_operators"] = surface.get("operators")
    props["adv_units"] = [unit["name"] for unit in report.get("units", [])]
    props["adv_units_removed"] = len(props["adv_units"])
    if report.get("witness_cost") is not None:
        props["adv_witness_cost"] = report["witness_cost"]


def check_adversary_log(content: str, props: dict) -> None:
    """Cross-check the log lines ``Adversary removed operator N: (...)`` against the report."""
    logged = re.findall(r"^Adversary removed operator \d+: (.+)$", content, re.M)
    if "adv_removed_ops" not in props:
        if logged:
            props["adv_removed_ops"] = logged
            props["adv_removed"] = len(logged)
        return
    if logged != props["adv_removed_ops"]:
        props.add_unexplained_error("adversary log and report disagree on the removed operators")


def parse_validation(content: str, props: dict) -> None:
    """``validation.json`` written by the run's ``validate`` command."""
    if not content.strip():
        if props.get("cost") is not None:
            props["val_status"] = "missing"
        return
    record = json.loads(content)
    props["val_status"] = record["status"]
    if record.get("cost") is not None:
        props["val_cost"] = record["cost"]
    if record.get("reason"):
        props["val_reason"] = record["reason"]
    props["val_uses_removed"] = len(record.get("uses_removed", []))
    props["invalid_plan"] = int(record["status"] == "invalid")


def adversary_parser() -> Parser:
    parser = Parser()
    parser.add_pattern("adv_time_log", r"^Adversary time: ([\d.]+)s$", type=float, flags="M")
    parser.add_function(parse_adversary_report, file="adversary.json")
    parser.add_function(check_adversary_log)
    return parser


def outcome_parser() -> Parser:
    parser = Parser()
    parser.add_function(map_extra_exit_codes)
    parser.add_function(add_outcome)
    return parser


def validation_parser() -> Parser:
    parser = Parser()
    parser.add_function(parse_validation, file="validation.json")
    return parser


def parse_frontier(content: str, props: dict) -> None:
    """``frontier.json`` of ``robustness-curve``: whether it is complete, its points and their number."""
    written = _json(content, props, "frontier.json")
    if written is None:
        return
    try:
        points = [[int(p["budget"]), p["optimum"]] for p in written["frontier"]]
    except (ValueError, KeyError, TypeError):
        props.add_unexplained_error("frontier.json is not a frontier")
        return
    props["frontier_complete"] = int(written.get("complete") is True)
    props["frontier"] = points  # [budget, optimal cost or None (unsolvable)]
    props["frontier_size"] = len(points)


def parse_curve(content: str, props: dict) -> None:
    """``curve.json``: the unattacked optimum, the planner calls, the units and why a budget was left open."""
    curve = _json(content, props, "curve.json")
    if curve is None:
        return
    if curve.get("seconds") is not None:
        props["frontier_time"] = curve["seconds"]
    props["base_cost"] = curve.get("base_cost")
    props["planner_calls"] = curve.get("planner_calls")
    props["adv_unit"] = curve.get("units", "operator")
    props["adv_surface_units"] = curve.get("surface_units")
    open_rows = [row for row in curve.get("rows", []) if not row.get("proved")]
    if open_rows:
        props["frontier_open_because"] = open_rows[-1].get("open_because")


def add_frontier_outcome(content: str, props: dict) -> None:
    """``frontier_status``: complete, incomplete (the curve's own limit), timeout (lab's limit), error;
    ``coverage``: complete within the time limit."""
    code = props.get("curve_exit_code")
    if props.get("curve_limit_hit"):  # lab's limit, above the curve's own
        status = "timeout"
    elif code == 0 and props.get("frontier_complete") == 1:
        status = "complete"
    elif code == 0 and "frontier_complete" in props:
        status = "incomplete"
    else:
        status = "error"
    props["frontier_status"] = props["error"] = status
    if "frontier_time" not in props and "curve_wall_time" in props:  # no curve.json: lab's clock
        props["frontier_time"] = props["curve_wall_time"]
    within = props.get("frontier_time", float("inf")) <= props.get("time_limit", float("inf"))
    props["coverage"] = int(status == "complete" and within)


def frontier_parsers() -> list[Parser]:
    """The parsers of ``stackelberg.py``'s runs (command ``curve``; lab writes its time and exit code)."""
    parser = Parser()
    parser.add_pattern("curve_wall_time", r"curve wall-clock time: ([\d.]+)s$", type=float, file="driver.log",
                       flags="M")
    parser.add_pattern("curve_cpu_time", r"curve CPU time: ([\d.]+)s$", type=float, file="driver.log", flags="M")
    parser.add_pattern("curve_exit_code", r"curve exit code: (-?\d+)$", type=int, file="driver.log", flags="M")
    parser.add_pattern("curve_limit_hit", r"curve exceeded (CPU|wall-clock) time limit", type=str, file="driver.log")
    parser.add_function(parse_frontier, file="frontier.json")
    parser.add_function(parse_curve, file="curve.json")
    outcome = Parser()
    outcome.add_function(add_frontier_outcome)
    return [parser, outcome]


def parse_external_run(content: str, props: dict) -> None:
    """An external planner's run (``driver.log``: lab's exit code and limits): solved when it wrote the
    plan file (cost: the validator's, else the plan's length), proved unsolvable when its log matches its
    ``unsolvable_pattern``; else gave up (a limit, or exit 0) or an error (an unexplained one: it failed)."""
    from validate_plan import find_plan, plan_steps

    found = re.search(r"planner exit code: (-?\d+)$", content, re.M)
    code = props["planner_exit_code"] = int(found.group(1)) if found else None
    limit_hit = re.search(r"planner exceeded (CPU|wall-clock) time limit", content)
    log = Path("run.log").read_text(errors="replace") if Path("run.log").is_file() else ""
    timed = re.search(r"^External planner time: ([\d.]+)s$", log, re.M)
    pattern = static_properties(Path(".")).get("unsolvable_pattern")
    plan = find_plan(Path("."))
    if plan is not None:
        cost = props.get("val_cost")
        props["cost"] = cost if cost is not None else len(plan_steps(plan))
        if timed:
            props["planner_time"] = float(timed.group(1))
        outcome, error = "solved", "success"
    elif pattern and re.search(pattern, log, re.M):
        outcome, error = "unsolvable", "unsolvable"
    elif limit_hit or code == 0:
        outcome, error = "gave-up", "timeout" if limit_hit else "no-plan"
    else:
        outcome, error = "error", f"exit-code-{code}"
        props.add_unexplained_error(f"external planner exited with {code} without a plan")
    props["coverage"] = int(outcome == "solved")
    props["unsolvable"] = int(outcome == "unsolvable")
    props["error"] = error
    set_outcome(props, outcome)


def static_properties(run_dir: Path) -> dict:
    """The properties set when the run was built (lab gives parsers only what they parse)."""
    path = run_dir / STATIC_RUN_PROPERTIES_FILENAME
    return json.loads(path.read_text()) if path.is_file() else {}


class ForPlannerKind(Parser):
    """Runs *parsers* only on the runs of one planner kind (the run's static ``planner_kind``, FD if unset):
    FD's parsers read FD's logs and exit codes, an external planner's outcome has a parser of its own."""

    def __init__(self, kind: str, parsers: list[Parser]) -> None:
        super().__init__()
        self.kind = kind
        self.parsers = parsers

    def parse(self, run_dir, props) -> None:
        if static_properties(Path(run_dir)).get("planner_kind", "fd") == self.kind:
            for parser in self.parsers:
                parser.parse(run_dir, props)


def planner_parsers() -> list[Parser]:
    """The parsers of ``planner_robustness.py``'s runs: FD's and the outcome on FD runs, the validation on
    every run, then the external planners' outcome (it takes the validator's cost)."""
    external = Parser()
    external.add_function(parse_external_run, file="driver.log")
    fd = [ExitcodeParser(), TranslatorParser(), SingleSearchParser(), PlannerParser(), outcome_parser()]
    return [ForPlannerKind("fd", fd), validation_parser(), ForPlannerKind("external", [external])]


def all_parsers() -> list[Parser]:
    """In order: FD's parsers, then ours (the outcome needs FD's exit code and cost)."""
    return [ExitcodeParser(), TranslatorParser(), SingleSearchParser(), PlannerParser(),
            adversary_parser(), outcome_parser(), validation_parser()]


def suite_parsers() -> list[Parser]:
    """The parsers of ``robustness_suite.py``'s runs (command ``suite``): ``suite_attacks``, ``suite_errors``,
    ``suite_skipped`` (the task was done before), ``suite_seconds``, ``suite_exit_code``."""
    parser = Parser()
    parser.add_pattern("suite_exit_code", r"suite exit code: (-?\d+)$", type=int, file="driver.log", flags="M")
    for name, pattern in (("suite_attacks", r"(\d+) attacks run"), ("suite_skipped", r"(\d+) tasks already done"),
                          ("suite_errors", r"(\d+) errors,"), ("suite_seconds", r"errors, ([\d.]+) s;")):
        parser.add_pattern(name, rf"^make-robustness-suite: .*{pattern}", type=float if "seconds" in name else int,
                           file="run.log", flags="M")
    return [parser]
