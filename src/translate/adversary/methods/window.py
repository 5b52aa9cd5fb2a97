"""`window`: the paper's window heuristic (Algorithm 2, offline), the default method.

The adversary runs its own search on the target task. For every generated successor it forms
the window ending there (the parent chain's last n-1 states, the successor, the operators between
them; shorter near the initial state), normalizes it and looks it up in the table of advantageous
windows. A match removes that window's last operator, the one just applied, from the task and
from the adversary's search, which goes on; it stops at k removals, at the goal, when the search
space is exhausted (then the attacked task is unsolvable), when the removals cut the goal off in the
delete relaxation (keep=any; unsolvable too) or when time or expansions run out. That is
select=first; the default, select=rank (window_rank), lets the same search only collect the matches
and removes the k that raise h^FF most. Fewer than k matches leave the rest of the budget to fill=
(by default select=damage); where the removals leave the predicted plan's cost as it was, select=damage
attacks instead (window_rank_check).
"""

from __future__ import annotations

import time

from ...errors import SpecError
from ...resources import available_cores
from ..oracle import planner_config
from ..oracle.session import PLANNING_KEYS
from ..windows.task_search import ALGORITHMS, EXHAUSTED, GOAL, LIMIT, Search, SearchOutcome
from ..windows.plan_windows import matches_along, search_matcher
from ..windows.damage import RelaxedDamage
from ..windows.search_heuristics import HEURISTICS, is_native
from ..core.spec import Key, choice, non_negative_int, positive_float, positive_int, window_size
from ..windows.table_builder import BuildParameters
from ..windows.table_lookup import cache_path, cached_table, derived_table, given_table, shipped_table
from ..windows.task_view import TaskView
from ..windows.threat import agent_model
from ...translation import is_trivially_unsolvable
from ..windows.table import WindowTable, table_file
from ..core.method import AttackContext, AttackResult, Method, Removal, removals_of_units
from . import window_rank
from .window_units import UnitPicker
from .window_build_time import AUTO, build_seconds, build_time_value
from ..relaxed.cut import certified_cut
from ..relaxed.reachability import RelaxedTask, unsupported_features
from .fill import FILL_KEY, complete
from .window_damage import DEFAULT_VERIFY, damage_ranked
from .window_rank_check import CHECK_S, RankCheck, damage_instead

DEFAULT_SEARCH, DEFAULT_H = "astar", "add"
DEFAULT_EXPANSIONS = 200_000
DEFAULT_SEARCH_TIME = 10.0  # seconds: past this, matches are rare and fill= is the better use of time
# expansions without a removal before the window search hands over to fill=: on the paper domains every
# removal came within 600 expansions of the last (3 tasks each); openstacks p20_3 matched nothing in 42000 (10 s)
DEFAULT_STALL = 2000
DERIVED_TASKS, DERIVED_GOAL_SIZE, DERIVED_CALL_TIME = 20, 3, 1.0
DEFAULT_CUT_TIME = 1.0  # seconds: small landmarks, when they exist, are found in well under that


class WindowMethod(Method):
    name = "window"
    summary = "the window heuristic: match table windows during the adversary's own search"
    keys = (
        Key("table", table_file, None, "window table (default: shipped for the domain, else derived+cached)"),
        Key("search", choice(*ALGORITHMS), None, f"adversary's search (table's choice, else {DEFAULT_SEARCH})"),
        Key("h", choice(*HEURISTICS), None, f"adversary's heuristic (table's choice, else {DEFAULT_H})"),
        Key("window", window_size, None, "states per window, n (the table's; 4 when building one)"),
        Key("select", choice("auto", "rank", "first", "plan", "damage"), "auto",
            "rank: the search's matches ranked by relaxed damage (h^FF), the k that hurt most; "
            "first: every match during the search, in order (Algorithm 2); plan: matches on the adversary's own plan "
            "first (stronger on some domains, slower: it searches to the goal); damage: units breaking the "
            "planner's plan, ranked by relaxed damage and table count, the best verify= re-planned; auto: "
            "damage under keep=solvable, a surface, units or a Stackelberg task, else rank, checked by re-planning "
            "the predicted plan without its removals (damage instead where that cost no more; first with damage=none)"),
        Key("check-time", positive_float, CHECK_S,
            "select=auto on a plain task: search seconds (FD's max_time) for each of the two plans that check "
            "rank's removals, the first planned beside rank's search; where it runs out, rank stands unchecked"),
        Key("verify", non_negative_int, DEFAULT_VERIFY,
            "select=damage: candidates re-planned at a time, best-ranked first, until one raises the cost (0: none, the estimate decides)"),
        Key("alternatives", choice("on", "off"), "on",
            "select=damage with budget for two or more: also try a removal together with what the agent falls back "
            "on without it (one re-plan each), taken when that adds more cost per budget unit than one removal"),
        Key("swap", choice("on", "off"), "on",
            "select=damage against an optimal prediction: at the end, swap one removal for a unit of the agent's "
            "final plan while that raises the cost (a known plan avoiding the swapped set bounds most without a call)"),
        Key("cut", choice("landmark", "none"), "landmark",
            "landmark: when the delete relaxation has a landmark of at most k operators, remove it "
            "(certified unsolvable, no table needed); none: the window search alone"),
        Key("cut-time", positive_float, DEFAULT_CUT_TIME, "maximum seconds looking for that landmark"),
        Key("damage", choice("relaxed", "none"), "relaxed",
            "select=first: relaxed: a match is removed at once only if removing its operator raises h_add of the "
            "state it is applied in (other matches wait for the budget left at the end); none: every match "
            "(Algorithm 2 as printed; select=auto then means first)"),
        Key("threat", choice("auto", "blackbox", "agent-heuristic"), "auto",
            "blackbox: own heuristic; agent-heuristic: the agent's --search heuristic when implemented; "
            "auto: agent-heuristic for the window search without search=/h=; for select=damage the agent's "
            "own plans when its search is satisficing and answers the unattacked task in 4 CPU s, else blackbox"),
        Key("expansions", positive_int, DEFAULT_EXPANSIONS, "maximum expansions of the adversary's search"),
        Key("search-time", positive_float, DEFAULT_SEARCH_TIME, "maximum seconds of the adversary's search"),
        Key("stall", non_negative_int, DEFAULT_STALL,
            "expansions without a removal (select=rank: without a new candidate) after which the window search "
            "stops and fill= takes the rest (0: no such stop)"),
        Key("tasks", positive_int, DERIVED_TASKS, "derived training tasks when a table must be built"),
        Key("goal-size", positive_int, DERIVED_GOAL_SIZE, "largest goal subset of derived training tasks"),
        Key("build-time", build_time_value, AUTO,
            "seconds a first attack on a domain without a table may spend building one (the rest is built "
            "by later attacks); auto: as long as bruteforce would take on this task; 0: none"),
        FILL_KEY,
    ) + PLANNING_KEYS

    units = True
    picker: UnitPicker | None = None  # a threat model's units; None: any operator, one at a time

    def _full(self, context: AttackContext, result: AttackResult) -> bool:
        return self.picker.full() if self.picker is not None else len(result.removals) >= context.k

    def attack(self, context: AttackContext) -> AttackResult:
        result = AttackResult()
        self.picker = None if context.model.is_plain else UnitPicker(context, result.plans)
        given = self._given_table(context)  # first: a table for another domain is an error even if unused
        if is_trivially_unsolvable(context.task):
            result.attacked_unsolvable = True
            result.notes.append("the translator proved the task unsolvable; nothing to remove")
            result.extra.update({"table": None, "matches": 0})
            return result
        if context.k == 0:
            result.extra.update({"table": None, "matches": 0})
            return result
        if context.spec.options.get("cut", "landmark") == "landmark" and certified_cut(context, result):
            result.extra.update({"cut": "landmark", "table": None, "matches": 0})
            return result
        result.extra["cut"] = "none"
        select = context.spec.options.get("select", "auto")
        checked = select == "auto"  # rank's removals checked by a re-plan (window_rank_check)
        if select == "auto":
            # damage=none asks for Algorithm 2 as printed: matches removed as the search meets them
            printed = context.spec.options.get("damage") == "none"
            select = "damage" if not context.model.is_plain else "first" if printed else "rank"
        table, table_notes = given or self._table(context, build=select != "damage")
        result.notes += table_notes
        algorithm, heuristic, threat, threat_note = self._search_choice(context, table)
        if threat_note:
            result.notes.append(threat_note)
        view = TaskView(context.task)
        result.extra.update({"table": table.source, "table_windows": len(table.entries),
                             "search": algorithm, "h": heuristic,
                             "threat": threat,  # select=damage: whose plans it predicts (damage_ranked)
                             "select": select})
        if select == "damage":
            damage_ranked(context, table, view, result, context.spec.options.get("verify", DEFAULT_VERIFY))
            result.extra["matches"] = result.extra["damage"]["table_ranked"]
            return complete(context, result)
        if select == "rank":
            check = RankCheck(context) if checked else None  # its first plan runs beside rank's search
            try:
                self._ranked(context, table, algorithm, heuristic, result, view)
                result.extra["matches"] = result.extra["search_matches"]
                result = complete(context, result, auto="damage")
                fell_short = check is not None and check.fell_short(context, result)
            finally:
                if check is not None:
                    check.close()
            return complete(context, damage_instead(context, table, view, result)) if fell_short else result
        if select == "plan":
            self._plan_guided(context, table, algorithm, heuristic, result, view)
        if not self._full(context, result) and result.attacked_unsolvable is None:
            self._search(context, table, algorithm, heuristic, result, view)
        result.extra["matches"] = result.extra.get("plan_matches", 0) + result.extra.get("search_matches", 0)
        # too few matches (openstacks: none on 3 of 4 tasks): select=damage fills the budget, unless as printed
        return complete(context, result, auto="none" if context.spec.options.get("damage") == "none" else "damage")

    # --- the table ------------------------------------------------------------------------
    @staticmethod
    def _given_table(context: AttackContext) -> tuple[WindowTable, list[str]] | None:
        """`table=PATH`, loaded and checked against the domain (TableError, an input error)."""
        options = context.spec.options
        if not options.get("table"):
            return None
        table, note = given_table(options["table"], context.domain)
        window = options.get("window")
        if window is not None and window != table.window_size:
            raise SpecError(f"window={window} but table {options['table']} has windows of "
                            f"{table.window_size} states")
        return table, [note] if note else []

    def _table(self, context: AttackContext, build: bool = True) -> tuple[WindowTable, list[str]]:
        """A shipped table for the domain, else one derived from the target problem (cached). Without
        `build` (select=damage, where the table only breaks ties) a table not yet cached is not built:
        the attack goes on without one, as fast on a new domain as on a known one."""
        options, domain = context.spec.options, context.domain
        window = options.get("window")
        if domain is not None:
            table = shipped_table(domain, window)
            if table is not None:
                return table, []
        primary, fallback = planner_config.from_options(options)
        params = BuildParameters(tasks=options["tasks"], window=window or 4, seed=context.spec.seed,
                                 planner=primary.name, fallback=fallback.name if fallback else "none",
                                 call_time=options.get("planner-time") or DERIVED_CALL_TIME,
                                 jobs=options.get("jobs") or min(2, available_cores()), source="derived from the target problem")
        if not build:  # a cached table as it is, even one a first attack left partial
            notes: list[str] = []
            cached = cached_table(cache_path(domain, params, options["goal-size"]), notes) if domain else None
            if cached is not None:
                return cached, notes
            empty = WindowTable({}, {"window": window or 4}, source="none")
            return empty, notes + ["select=damage: no shipped or cached table for this domain; candidates are "
                                   "ranked by relaxed damage alone (build-window-table.py or table= adds table counts)"]
        # without the domain there is no cache, so no later attack to finish a build cut short: build it all
        return derived_table(context.task, domain, params, options["goal-size"], primary, fallback,
                             context.budget, context.log,
                             build_time=None if domain is None else lambda: build_seconds(context))

    @staticmethod
    def _search_choice(context: AttackContext, table: WindowTable) -> tuple[str, str, str, str | None]:
        """The window search's algorithm and heuristic, the threat model they come from, and a note.

        threat=auto mirrors the agent's search when the adversary implements it and no search=/h= is
        given (barman cut=none k=4, the paper's agent: 75 % -> 100 %), else the table's own."""
        options = context.spec.options
        algorithm = options.get("search") or table.attack.get("search") or DEFAULT_SEARCH
        heuristic = options.get("h") or table.attack.get("h") or DEFAULT_H
        threat = options.get("threat", "auto")
        if threat == "auto" and (options.get("search") or options.get("h")):
            threat = "blackbox"
        if threat == "blackbox":
            return algorithm, heuristic, threat, None
        agent_algorithm, agent_heuristic = agent_model(context.agent_search)
        if agent_algorithm is None:
            note = None if threat == "auto" else f"threat=agent-heuristic: {agent_heuristic}; using {algorithm}, h={heuristic}"
            return algorithm, heuristic, "blackbox", note
        return options.get("search") or agent_algorithm, agent_heuristic, "agent-heuristic", None

    # --- Algorithm 2 ----------------------------------------------------------------------
    def _deadline(self, context: AttackContext) -> float:
        remaining = context.budget.remaining()
        seconds = context.spec.options["search-time"]
        return time.monotonic() + (seconds if remaining is None else min(seconds, remaining))

    def _plan_guided(self, context: AttackContext, table: WindowTable, algorithm: str, heuristic: str,
                     result: AttackResult, view: TaskView) -> None:
        """Slide the table's windows along the adversary's own plan, its guess of where the agent goes;
        remove the best-supported match (highest count, earliest step), re-plan, repeat up to k."""
        deadline = self._deadline(context)  # one search-time for all the re-planning
        while not self._full(context, result) and time.monotonic() < deadline:
            outcome = Search(view, algorithm, heuristic, max_expansions=context.spec.options["expansions"],
                             deadline=deadline).run()
            result.extra["plan_searches"] = result.extra.get("plan_searches", 0) + 1
            if outcome.status == EXHAUSTED:
                result.attacked_unsolvable = True
                return
            if outcome.status != GOAL:
                return
            best = None
            for _, op, entry in matches_along(view, table, outcome.plan):
                if best is None or entry.count > best[0].count:
                    best = (entry, op)
            if best is None:
                return
            entry, op = best
            if self.picker is not None:
                unit = self.picker.unit_for(op)
                if unit is None:
                    return
                for removed in self.picker.take(unit):
                    view.remove(removed)
                result.units = list(self.picker.chosen)
                result.removals += removals_of_units(context, [unit], f"window match on the adversary's plan {entry.key}")
                result.extra["plan_matches"] = result.extra.get("plan_matches", 0) + 1
                continue
            view.remove(op)
            result.removals.append(Removal(
                op, context.task.operators[op].name,
                reason=f"window match on the adversary's plan {entry.key} (count {entry.count})"))
            result.extra["plan_matches"] = result.extra.get("plan_matches", 0) + 1
            context.log(f"Adversary window match on plan {len(result.removals)}: {context.task.operators[op].name}")

    def _ranked(self, context: AttackContext, table: WindowTable, algorithm: str, heuristic: str,
                result: AttackResult, view: TaskView) -> None:
        """select=rank (window_rank): the search collects, then the greedy choice removes."""
        cap, stall = context.spec.options["expansions"], context.spec.options.get("stall", DEFAULT_STALL)
        search = Search(view, algorithm, heuristic, max_expansions=min(cap, stall) if stall else cap,
                        deadline=self._deadline(context))
        outcome, candidates = window_rank.collect(context, table, view, search, stall, cap)
        stalled = _stalled(search, outcome, cap)
        if outcome.status == EXHAUSTED:
            result.attacked_unsolvable = True
            result.notes.append("the adversary's search proved the task unsolvable; nothing to remove")
        else:
            for unit in window_rank.choose(context, view, candidates, result):
                if self.picker is not None:
                    self.picker.take(unit)  # so that _full sees the budget spent
        self._search_figures(context, result, search, outcome, stall if stalled else 0, len(candidates))
        result.extra["rank_candidates"] = len(candidates)

    def _search_figures(self, context: AttackContext, result: AttackResult, search: Search, outcome: SearchOutcome,
                        stalled: int, matches: int) -> None:
        """The window search's notes and report figures (select=first and rank); `stalled`: the stall=
        that ended the search, 0 when something else did."""
        if context.budget.expired():
            result.timed_out = True
        if not self._full(context, result) and not result.attacked_unsolvable:
            why = {GOAL: "the search reached the goal"}.get(outcome.status, f"search {outcome.status}")
            if stalled:
                why = f"stall={stalled}: that many expansions without a removal or a new candidate"
            result.notes.append(f"window: {len(result.removals)} matches for k={context.k} ({why})")
        result.extra.update({
            "search_matches": matches, "stalled": bool(stalled),
            "native_heuristic": is_native(search.h),
            "search_status": outcome.status, "expansions": outcome.expansions,
            "generated": outcome.generated, "search_seconds": round(outcome.seconds, 4),
            "expansions_per_second": round(outcome.expansions_per_second, 1),
            "adversary_plan_cost": outcome.cost})

    def _search(self, context: AttackContext, table: WindowTable, algorithm: str, heuristic: str,
                result: AttackResult, view: TaskView) -> None:
        match = search_matcher(view, table)
        matches: list[str] = []
        cap, stall = context.spec.options["expansions"], context.spec.options.get("stall", DEFAULT_STALL)
        deferred: dict[int, str] = {}  # matched operators whose removal looked harmless, in order
        damage = RelaxedDamage(view) if context.spec.options.get("damage", "relaxed") == "relaxed" else None
        checks = not (context.model.keep_solvable or unsupported_features(context.task))
        relaxed: RelaxedTask | None = None  # built at the first removal: most searches remove nothing

        def cut_off(search: Search) -> None:
            """Stop once the removals cut the goal off in the delete relaxation: the task is unsolvable and
            nothing left to match matters (openstacks p20_1: its one match, then 10 s of search)."""
            nonlocal relaxed
            if not checks:
                return
            relaxed = relaxed or RelaxedTask(context.task)
            if not relaxed.goal_reachable(frozenset(result.indices)):
                result.attacked_unsolvable = True
                search.stop()

        def remove(search: Search, op: int, reason: str) -> bool:
            """Remove the match's operator (its unit under a threat model); False when it cannot go."""
            if stall:
                search.max_expansions = min(cap, search.outcome.expansions + stall)
            if self.picker is not None:
                unit = self.picker.unit_for(op)
                if unit is None:
                    return False
                for removed in self.picker.take(unit):
                    search.remove_operator(removed)
                    deferred.pop(removed, None)
                result.units = list(self.picker.chosen)
                result.removals += removals_of_units(context, [unit], reason)
                context.log(f"Adversary window match {len(result.units)}: {context.model.units[unit].name}")
                if self.picker.full():
                    search.stop()
                cut_off(search)
                return True
            search.remove_operator(op)
            deferred.pop(op, None)
            result.removals.append(Removal(op, context.task.operators[op].name, reason=reason))
            context.log(f"Adversary window match {len(result.removals)}: {context.task.operators[op].name}")
            if len(result.removals) >= context.k:
                search.stop()
            cut_off(search)
            return True

        def on_generate(search: Search, parent: int, op: int, child) -> bool:
            entry = match(search, parent, op, child)
            if entry is None:
                return False
            matches.append(entry.key)
            reason = f"window match {entry.key} (count {entry.count}, first seen in {entry.first_task})"
            if damage is not None and not damage.hurts(search.states[parent], op):
                deferred.setdefault(op, reason + ", no relaxed damage")
                return False
            return remove(search, op, reason)

        search = Search(view, algorithm, heuristic, on_generate if table.entries else None,
                        max_expansions=min(cap, stall) if stall else cap, deadline=self._deadline(context))
        outcome = search.run()
        stalled = _stalled(search, outcome, cap)  # before the deferred removals move the limit
        for op, reason in list(deferred.items()):
            if self._full(context, result) or outcome.status == EXHAUSTED or result.attacked_unsolvable:
                break
            remove(search, op, reason)
        if outcome.status == EXHAUSTED:
            result.attacked_unsolvable = True
            if not result.removals:
                result.notes.append("the adversary's search proved the task unsolvable; nothing to remove")
        self._search_figures(context, result, search, outcome, stall if stalled else 0, len(matches))
        result.extra["relaxed_damage_checks"] = damage.checks if damage else 0


def _stalled(search: Search, outcome: SearchOutcome, cap: int) -> bool:
    """Whether the stall's limit, not expansions= or search-time=, ended the search."""
    return outcome.status == LIMIT and search.max_expansions < cap and outcome.expansions > search.max_expansions
