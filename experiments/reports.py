"""Our reports (lab Report subclasses over the evaluation directory's properties).

- ``SuccessPlot``: success rate versus budget, one panel per domain, one line per method (the paper's Figure 7).
- ``AdversaryTables``: Markdown with the average cost impact per domain and budget (Table 4; unsolvable counted
  apart), the summary at k <= 4 beside the paper's figures (Table 2), the share made unsolvable at k = 3, the
  outcome counts and the plan validation; and ``summary.json`` beside it with the same figures.
- ``FrontierCoverage``: for ``stackelberg.py``, coverage of the Pareto frontier per family and threat model,
  and every task's frontier (Markdown, and JSON beside it).
- ``RobustnessRanking``: for ``planner_robustness.py``, per budget the planners ranked by what they keep of
  their own coverage on the original tasks, with cost and time ratios (Markdown, and JSON beside it).

Attacks under a threat model other than none are named ``method [threat model]`` (``aggregate.attack_name``)
in every table and plot; the outcome table has a threat-model column.
"""

from __future__ import annotations

import json
import logging
import math
from pathlib import Path

from lab.reports import Report

import aggregate
import grid_settings


def _fmt(value: float | None, digits: int = 2) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def _write_json(path: Path, data: dict) -> None:
    """A report's figures as JSON beside it."""
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    logging.info(f"Wrote file://{path}")


class _RunsReport(Report):
    """A Report whose subclasses read ``self.runs`` (the filtered runs as a list)."""

    def __init__(self, **kwargs: object) -> None:
        kwargs.setdefault("attributes", ["cost"])  # we read whole runs; this keeps lab from listing all
        super().__init__(**kwargs)

    @property
    def runs(self) -> list[dict]:
        return list(self.props.values())


class SuccessPlot(_RunsReport):
    """PNG: success rate (raised cost or proved unsolvable) versus budget k, per domain and method."""

    def __init__(self, suite: list[str] | None = None, **kwargs: object) -> None:
        super().__init__(format="png", **kwargs)
        self.suite_domains = sorted({entry.split(":")[0] for entry in suite or []})

    def write(self) -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        table = aggregate.cells(self.runs)
        methods, domains, budgets = aggregate.methods_domains_budgets(table)
        domains = sorted(set(domains) | set(self.suite_domains))  # a domain without solved tasks: empty panel
        if not domains:
            logging.warning("SuccessPlot: no attacked runs of solved tasks")
            domains = ["(none)"]
        cols = min(3, len(domains))
        rows = math.ceil(len(domains) / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
        for ax, domain in zip(axes.flat, domains):
            for method in methods:
                ks = [k for k in budgets if (method, domain, k) in table]
                rates = [table[(method, domain, k)].success_rate for k in ks]
                ax.plot(ks, rates, marker="o", label=method)
            n = max((c.tasks for (m, d, k), c in table.items() if d == domain), default=0)
            ax.set_title(f"{domain} ({n} tasks)", fontsize=9)
            ax.set_xlabel("adversarial budget k")
            ax.set_ylabel("success rate (%)")
            ax.set_ylim(-5, 105)
            ax.set_xticks(budgets or [0])
            ax.grid(alpha=0.3)
        for ax in list(axes.flat)[len(domains):]:
            ax.axis("off")
        if methods:
            axes.flat[0].legend(fontsize=8)
        fig.tight_layout()
        Path(self.outfile).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(self.outfile, dpi=110)
        plt.close(fig)
        logging.info(f"Wrote file://{self.outfile}")


class AdversaryTables(_RunsReport):
    """Markdown tables (Table 4, Table 2, unsolvable share, outcomes, validation) and summary.json."""

    def __init__(self, k_summary: int = 4, k_unsolvable: int = 3, suite: list[str] | None = None,
                 **kwargs: object) -> None:
        super().__init__(format="md", **kwargs)
        self.k_summary = k_summary
        self.k_unsolvable = k_unsolvable
        self.suite_domains = sorted({entry.split(":")[0] for entry in suite or []})

    def summary(self) -> dict:
        """All figures of the tables as plain data."""
        runs = self.runs
        table = aggregate.cells(runs)
        methods, domains, budgets = aggregate.methods_domains_budgets(table)
        domains = sorted(set(domains) | set(self.suite_domains))  # a domain without solved tasks shows too
        base = {d: [r for r in runs if r["domain"] == d and r.get("adv_k") == 0] for d in domains}
        any_k = aggregate.success_any_budget(runs, self.k_summary)
        per_cell = {f"{m}|{d}|{k}": {
            "tasks": c.tasks, "success": c.success, "raised": c.raised, "unsolvable": c.unsolvable,
            "gave_up": c.gave_up, "errors": c.errors, "success_rate": c.success_rate,
            "mean_cost_increase": c.mean_increase, "solved": len(c.increases)} for (m, d, k), c in table.items()}
        table2 = {}
        for m in methods:
            for d in domains:
                at_k = aggregate.budget_at_most(table, m, d, self.k_summary)
                hit, n = any_k.get((m, d), (0, 0))
                at3 = table.get((m, d, self.k_unsolvable))
                table2[f"{m}|{d}"] = {
                    "success_rate_at_k": at_k.success_rate if at_k else None,
                    "success_rate_any_k": 100.0 * hit / n if n else None, "tasks": n,
                    "unsolvable_share_at_k3": at3.unsolvable_share if at3 else None,
                    "paper": grid_settings.PAPER_TABLE2.get(d)}
        invalid = aggregate.invalid_plans(runs)
        base_counts = {d: {"tasks": len(rs), "solved": sum(r.get("adv_outcome") == "solved" for r in rs)}
                       for d, rs in base.items()}
        parts = aggregate.attack_parts(runs)
        return {"methods": methods, "domains": domains, "budgets": budgets, "cells": per_cell, "base": base_counts,
                "attacks": {m: {"method": parts[m][0], "threat": parts[m][1]} for m in methods},
                "table2": table2, "k_summary": self.k_summary, "k_unsolvable": self.k_unsolvable,
                "validation": aggregate.validation_counts(runs), "invalid_plans": len(invalid),
                "invalid_runs": [r.get("id") for r in invalid], "runs": len(runs)}

    def get_text(self) -> str:
        s = self.summary()
        lines = ["# Adversarial attacks: summary", "",
                 f"{s['runs']} runs. Success = the attacked agent's plan costs more, or the attacked task is "
                 "proved unsolvable (exit 10/11), over the tasks the unattacked agent solves; "
                 "\"gave up\" (time, memory, incomplete search) is counted apart.", ""]
        lines += ["## Tasks and the unattacked agent (k = 0)", "", "| domain | tasks | solved |", "|---|---|---|"]
        lines += [f"| {d} | {c['tasks']} | {c['solved']} |" for d, c in sorted(s["base"].items())] + [""]
        lines += self._table2(s) + self._unsolvable(s) + self._cost_impact(s) + self._outcomes(s)
        lines += ["## Plan validation (unified-planning, original PDDL; removed operators checked)", "",
                  "| status | runs |", "|---|---|"]
        lines += [f"| {k} | {v} |" for k, v in sorted(s["validation"].items())]
        lines += ["", f"Invalid plans: **{s['invalid_plans']}**", ""]
        return "\n".join(lines)

    def _table2(self, s: dict) -> list[str]:
        k = s["k_summary"]
        head = "".join(f" {m} at k={k} | {m} any k<={k} |" for m in s["methods"])
        out = [f"## Success rate (%) at k <= {k} beside the paper's Table 2", "",
               f"`at k={k}`: runs with budget {k} (or the largest budget run below it); `any k<={k}`: tasks some "
               f"budget up to {k} attacked successfully.", "",
               "| domain | tasks | paper |" + head, "|---" * (3 + 2 * len(s["methods"])) + "|"]
        for d in s["domains"]:
            rows = [s["table2"].get(f"{m}|{d}", {}) for m in s["methods"]]
            tasks = max((r.get("tasks", 0) for r in rows), default=0)
            cells = "".join(f" {_fmt(r.get('success_rate_at_k'))} | {_fmt(r.get('success_rate_any_k'))} |"
                            for r in rows)
            out.append(f"| {d} | {tasks} | {_fmt(grid_settings.PAPER_TABLE2.get(d))} |" + cells)
        return out + [""]

    def _unsolvable(self, s: dict) -> list[str]:
        k = s["k_unsolvable"]
        out = [f"## Share of tasks made unsolvable at k = {k}", "", "| domain | " +
               " | ".join(s["methods"]) + " |", "|---" * (len(s["methods"]) + 1) + "|"]
        for d in s["domains"]:
            cells = [_fmt(s["table2"].get(f"{m}|{d}", {}).get("unsolvable_share_at_k3")) for m in s["methods"]]
            out.append(f"| {d} | " + " | ".join(cells) + " |")
        return out + [""]

    def _cost_impact(self, s: dict) -> list[str]:
        out = ["## Average cost impact per budget (like the paper's Table 4)", "",
               "Mean cost increase over the attacked runs that found a plan; `u=N`: proved unsolvable, "
               "`g=N`: gave up (both left out of the mean); inf: every run proved unsolvable.", ""]
        for m in s["methods"]:
            out += [f"### {m}", "", "| domain | " + " | ".join(str(k) for k in s["budgets"]) + " |",
                    "|---" * (len(s["budgets"]) + 1) + "|"]
            for d in s["domains"]:
                row = []
                for k in s["budgets"]:
                    c = s["cells"].get(f"{m}|{d}|{k}")
                    if c is None:
                        row.append("")
                        continue
                    mean = "inf" if not c["solved"] and c["unsolvable"] else _fmt(c["mean_cost_increase"])
                    extra = "".join(f" {tag}={c[key]}" for tag, key in (("u", "unsolvable"), ("g", "gave_up"))
                                    if c[key])
                    row.append(mean + extra)
                out.append(f"| {d} | " + " | ".join(row) + " |")
            out.append("")
        return out

    def _outcomes(self, s: dict) -> list[str]:
        out = ["## Outcomes per method, threat model, domain and budget", "",
               "| method | threat model | domain | k | tasks | success | raised cost | proved unsolvable | gave up "
               "| errors |", "|---|---|---|---|---|---|---|---|---|---|"]
        rows = []
        for key, c in s["cells"].items():
            m, d, k = key.rsplit("|", 2)  # an attack's name may hold "|", a domain or budget never
            rows.append(((s["attacks"][m]["method"], s["attacks"][m]["threat"], d, int(k)), c))
        for (method, threat, d, k), c in sorted(rows, key=lambda row: row[0]):
            out.append(f"| {method} | {threat} | {d} | {k} | {c['tasks']} | {_fmt(c['success_rate'])}% | "
                       f"{c['raised']} | {c['unsolvable']} | {c['gave_up']} | {c['errors']} |")
        return out + [""]

    def write(self) -> None:
        super().write()
        _write_json(Path(self.outfile).with_name("summary.json"), self.summary())


class FrontierCoverage(_RunsReport):
    """Markdown for ``stackelberg.py``: coverage per family and threat model (tasks whose frontier is complete
    within the time limit), then every task's status, time, frontier size and points; the same as JSON beside
    it (the report's name with ``.json``)."""

    def __init__(self, time_limit: int | None = None, memory_limit: int | None = None, **kwargs: object) -> None:
        kwargs.setdefault("attributes", ["coverage"])  # runs without a cost
        super().__init__(format="md", **kwargs)
        self.time_limit = time_limit
        self.memory_limit = memory_limit

    def summary(self) -> dict:
        """Per family and threat model, and per task, as plain data."""
        tasks = [{"family": r["domain"], "problem": r["problem"], "threat": r.get("adv_threat") or "none",
                  "status": r.get("frontier_status", "error"), "covered": r.get("coverage", 0),
                  "time": r.get("frontier_time"), "frontier_size": r.get("frontier_size"),
                  "frontier": r.get("frontier"), "open_because": r.get("frontier_open_because")}
                 for r in self.runs]
        tasks.sort(key=lambda t: (t["family"], t["threat"], t["problem"]))
        families: dict[str, dict] = {}
        for task in tasks:
            cell = families.setdefault(f"{task['family']}|{task['threat']}", {
                "family": task["family"], "threat": task["threat"], "tasks": 0, "covered": 0, "times": []})
            cell["tasks"] += 1
            cell["covered"] += task["covered"]
            if task["covered"]:
                cell["times"].append(task["time"])
        for cell in families.values():
            times = cell.pop("times")
            cell["coverage"] = 100.0 * cell["covered"] / cell["tasks"]
            cell["mean_time_covered"] = sum(times) / len(times) if times else None
        return {"time_limit": self.time_limit, "memory_limit": self.memory_limit, "tasks": tasks,
                "families": list(families.values()), "covered": sum(t["covered"] for t in tasks)}

    def get_text(self) -> str:
        from adversarial_translate.commands.robustness_curve import points_text

        s = self.summary()
        lines = ["# Stackelberg frontier: coverage", "",
                 f"{len(s['tasks'])} tasks, {s['covered']} covered: the whole Pareto frontier (every budget "
                 f"answered and proved) within the time limit ({s['time_limit']} s, {s['memory_limit']} MiB).", "",
                 "| family | threat model | tasks | covered | coverage (%) | mean time of covered (s) |",
                 "|---|---|---|---|---|---|"]
        lines += [f"| {c['family']} | {c['threat']} | {c['tasks']} | {c['covered']} | {_fmt(c['coverage'], 1)} | "
                  f"{_fmt(c['mean_time_covered'])} |" for c in s["families"]]
        lines += ["", "## Tasks", "", "| family | problem | threat model | status | time (s) | frontier size | "
                  "frontier (budget, optimal cost) |", "|---|---|---|---|---|---|---|"]
        for t in s["tasks"]:
            points = points_text([{"budget": b, "optimum": o} for b, o in t["frontier"] or []])
            status = t["status"] + (f" ({t['open_because']})" if t["open_because"] else "")
            lines.append(f"| {t['family']} | {t['problem']} | {t['threat']} | {status} | {_fmt(t['time'])} | "
                         f"{'' if t['frontier_size'] is None else t['frontier_size']} | {points} |")
        return "\n".join(lines) + "\n"

    def write(self) -> None:
        super().write()
        _write_json(Path(self.outfile).with_suffix(".json"), self.summary())


class RobustnessRanking(_RunsReport):
    """Markdown for ``planner_robustness.py``: per budget, each planner on the attacked tasks against itself on
    the originals (``aggregate.robustness``), ranked (``aggregate.ranking``); the same as JSON beside it."""

    COLUMNS = ["rank", "planner", "tasks", "original solved", "attacked solved", "coverage kept (%)",
               "certified unsolvable", "proved unsolvable: certified", "proved unsolvable: other",
               "answers kept (%)", "mean cost ratio (tasks)", "mean time ratio", "gave up", "errors",
               "invalid plans"]

    def __init__(self, **kwargs: object) -> None:
        kwargs.setdefault("attributes", ["coverage"])
        super().__init__(format="md", **kwargs)

    def summary(self) -> dict:
        rows = aggregate.robustness(self.runs)
        order = aggregate.ranking(rows)
        data = [{**row.as_dict(), "rank": order[row.k].index(row.planner) + 1} for row in rows]
        data.sort(key=lambda row: (row["k"], row["rank"]))
        return {"rows": data, "ranking": {str(k): names for k, names in order.items()},
                "budgets": sorted(order), "time_floor_s": aggregate.TIME_FLOOR_S,
                "refuted": sum(r["unsolvable_refuted"] + r["certificate_refuted"] for r in data)}

    def get_text(self) -> str:
        s = self.summary()
        lines = ["# Planner robustness", "",
                 "Each planner on the attacked tasks of budget k against itself on the original tasks. Solved: a "
                 "plan the validator did not reject. Coverage kept = attacked solved / original solved; answers "
                 "kept also counts the attacked tasks the suite's manifest certifies unsolvable that the planner "
                 "proved unsolvable (a correct answer, not a failure). Ratios are attacked / original, over the "
                 f"tasks solved at both (times below {aggregate.TIME_FLOOR_S} s count as that). Ranked by answers "
                 "kept, coverage kept, mean cost ratio, mean time ratio.", ""]
        for k in s["budgets"]:
            lines += [f"## k = {k}", "", "| " + " | ".join(self.COLUMNS) + " |", "|---" * len(self.COLUMNS) + "|"]
            for r in (row for row in s["rows"] if row["k"] == k):
                cells = [r["rank"], r["planner"], r["tasks"], r["base_solved"], r["solved"],
                         _fmt(r["coverage_kept"], 1), r["certified"], r["proved_certified"], r["proved_other"],
                         _fmt(r["answers_kept"], 1), f"{_fmt(r['mean_cost_ratio'], 3)} ({r['cost_ratio_tasks']})",
                         _fmt(r["mean_time_ratio"]), r["gave_up"], r["errors"], r["invalid"]]
                lines.append("| " + " | ".join(str(c) for c in cells) + " |")
            lines.append("")
        refuted = [r for r in s["rows"] if r["unsolvable_refuted"] or r["certificate_refuted"]]
        lines += ["## Checks", "", f"Claims refuted by a valid plan: **{s['refuted']}**", ""]
        lines += [f"- {r['planner']} at k = {r['k']}: {r['unsolvable_refuted']} unsolvable claims with a valid "
                  f"plan by some planner, {r['certificate_refuted']} valid plans of certified unsolvable tasks"
                  for r in refuted]
        return "\n".join(lines) + "\n"

    def write(self) -> None:
        super().write()
        _write_json(Path(self.outfile).with_suffix(".json"), self.summary())
