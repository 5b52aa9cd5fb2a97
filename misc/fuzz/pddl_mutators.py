"""Mutations of PDDL domain/problem pairs: tokens, parenthesised subtrees, symbols, whole files.

The translator must turn every one of them into a task or one line and exit 31, so mutations aim
at the places PDDL parsers trip on: unbalanced text, undefined names, odd nesting, features the
attacks refuse (derived predicates, conditional effects), and files that are not PDDL at all.
"""

from __future__ import annotations

import copy
import random
import re
from dataclasses import dataclass
from typing import Callable, Union

Node = Union[str, list]  # an atom or a parenthesised list of nodes

# A file input: bytes to write, or one of these markers (a directory, or nothing at that path).
DIRECTORY, MISSING = "<directory>", "<missing>"
FileInput = Union[bytes, str]

_TOKEN = re.compile(r";[^\n]*|\(|\)|[^\s()]+")
_FRESH = ("zz-undefined", "qq", "ünïcödé", "x1", "-", "?", "and", "either", "object", "1", "(", "")


@dataclass
class PddlMutation:
    """A mutated pair, what was done, and the exit code the run must end with, when certain."""

    domain: FileInput
    problem: FileInput
    what: list[str]
    expect: int | None = None


def tokens(text: str) -> list[str]:
    """PDDL tokens without comments (PDDL is case-insensitive; case is kept as written)."""
    return [t for t in _TOKEN.findall(text) if not t.startswith(";")]


def parse(text: str) -> list[Node] | None:
    """The top-level nodes, or None when the parentheses do not balance."""
    stack: list[list[Node]] = [[]]
    for token in tokens(text):
        if token == "(":
            stack.append([])
        elif token == ")":
            if len(stack) == 1:
                return None
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(token)
    return stack[0] if len(stack) == 1 else None


def render(nodes: list[Node]) -> str:
    """Text for the nodes: sections of a define on lines of their own, so reproducers stay readable."""
    def one(node: Node, depth: int) -> str:
        if isinstance(node, str):
            return node
        if depth <= 1 and any(isinstance(n, list) for n in node):
            inner = ("\n" + "  " * (depth + 1)).join(one(n, depth + 1) for n in node)
            return "(" + inner + ")"
        return "(" + " ".join(one(n, depth + 1) for n in node) + ")"
    return "\n".join(one(n, 0) for n in nodes) + "\n"


def balance(text: str) -> int:
    """Open minus close parentheses outside comments (0 for balanced text)."""
    toks = tokens(text)
    return toks.count("(") - toks.count(")")


def _lists(nodes: list[Node]) -> list[tuple[list[Node], int]]:
    """Every (parent, index) of a node below the top level, in document order."""
    found: list[tuple[list[Node], int]] = []

    def walk(parent: list[Node]) -> None:
        for index, child in enumerate(parent):
            found.append((parent, index))
            if isinstance(child, list):
                walk(child)
    for top in nodes:
        if isinstance(top, list):
            walk(top)
    return found


def _sections(nodes: list[Node], name: str) -> list[list[Node]]:
    """The `(:name ...)` sections of a define, e.g. `:action` or `:goal` (case-insensitive)."""
    out = []
    for top in nodes:
        if isinstance(top, list):
            out += [n for n in top if isinstance(n, list) and n and isinstance(n[0], str)
                    and n[0].lower() == name]
    return out


def _symbols(nodes: list[Node]) -> list[str]:
    """Names that are not keywords or variables: predicates, types, objects, actions."""
    seen: dict[str, None] = {}
    for parent, index in _lists(nodes):
        node = parent[index]
        if isinstance(node, str) and not node.startswith((":", "?")) and node.lower() not in (
                "define", "domain", "problem", "and", "not", "-", "or", "when", "forall", "exists"):
            seen[node] = None
    return list(seen)


def _fresh(rng: random.Random) -> str:
    return rng.choice(_FRESH[:4]) if rng.random() < 0.7 else rng.choice(_FRESH)


# Structural mutations of one parsed file: each changes `nodes` in place and says what it did.
def _delete_subtree(rng: random.Random, nodes: list[Node]) -> str:
    places = [(p, i) for p, i in _lists(nodes) if isinstance(p[i], list)]
    parent, index = rng.choice(places)
    gone = parent.pop(index)
    return f"delete subtree {render([gone]).strip()[:60]}"


def _duplicate_subtree(rng: random.Random, nodes: list[Node]) -> str:
    parent, index = rng.choice(_lists(nodes))
    parent.insert(index, copy.deepcopy(parent[index]))
    return f"duplicate {render([parent[index]]).strip()[:60]}"


def _swap_subtrees(rng: random.Random, nodes: list[Node]) -> str:
    places = _lists(nodes)
    (p1, i1), (p2, i2) = rng.choice(places), rng.choice(places)
    if p1[i1] is p2 or p2[i2] is p1:  # one inside the other: swap would make a cycle
        return "swap (skipped: nested)"
    p1[i1], p2[i2] = p2[i2], p1[i1]
    return "swap two subtrees"


def _move_subtree(rng: random.Random, nodes: list[Node]) -> str:
    parent, index = rng.choice(_lists(nodes))
    moved = parent.pop(index)
    targets = [p[i] for p, i in _lists(nodes) if isinstance(p[i], list)] or [parent]
    target = rng.choice(targets)
    target.insert(rng.randrange(len(target) + 1), moved)
    return "move a subtree"


def _rename(rng: random.Random, nodes: list[Node], old: str, new: str) -> None:
    for parent, index in _lists(nodes):
        if parent[index] == old:
            parent[index] = new


def _undefined_name(rng: random.Random, nodes: list[Node]) -> str:
    """One occurrence of a predicate, type or object name replaced by a name defined nowhere."""
    places = [(p, i) for p, i in _lists(nodes) if isinstance(p[i], str) and p[i] in _symbols(nodes)]
    if not places:
        return "undefined name (none)"
    parent, index = rng.choice(places)
    old, parent[index] = parent[index], _fresh(rng)
    return f"undefined name: one {old} -> {parent[index]}"


def _nested_term(rng: random.Random, nodes: list[Node]) -> str:
    """An argument replaced by a term, which STRIPS does not have: (at (at c1 sfo) sfo)."""
    atoms = [(p, i) for p, i in _lists(nodes) if isinstance(p[i], str) and i > 0
             and isinstance(p[0], str) and not p[0].startswith(":")]
    if not atoms:
        return "nested term (none)"
    parent, index = rng.choice(atoms)
    parent[index] = rng.choice([[parent[0], parent[index]], copy.deepcopy(parent), ["+", "1", parent[index]]])
    return "nested term"


def _empty_goal(rng: random.Random, nodes: list[Node]) -> str:
    goals = _sections(nodes, ":goal")
    if not goals:
        return "empty goal (no goal)"
    goal = goals[0]
    goal[1:] = rng.choice([[["and"]], [], [[]], [["or"]], [["not", ["and"]]]])
    return f"goal -> {render([goal]).strip()}"


def _conditional_effect(rng: random.Random, nodes: list[Node]) -> str:
    actions = _sections(nodes, ":action")
    if not actions:
        return "conditional effect (no action)"
    action = rng.choice(actions)
    if ":effect" not in action or ":precondition" not in action:
        return "conditional effect (no effect)"
    at = action.index(":effect") + 1
    condition = copy.deepcopy(action[action.index(":precondition") + 1])
    effect = action[at] if at < len(action) else ["and"]
    wrapped: Node = ["when", condition, effect]
    if rng.random() < 0.5:
        wrapped = ["forall", ["?zz"], wrapped]
    action[at:at + 1] = [wrapped]
    _require(nodes, ":conditional-effects", rng)
    return "conditional effect"


def _derived_predicate(rng: random.Random, nodes: list[Node]) -> str:
    """A derived predicate (sometimes negatively self-referential) used in a precondition."""
    define = next((n for n in nodes if isinstance(n, list)), None)
    actions = _sections(nodes, ":action")
    if define is None or not actions:
        return "derived predicate (no action)"
    preds = _sections(nodes, ":predicates")
    body: Node = ["not", ["derived-p"]] if rng.random() < 0.3 else (
        copy.deepcopy(rng.choice(preds[0][1:])) if preds and len(preds[0]) > 1 else ["and"])
    if preds:
        preds[0].append(["derived-p"])
    define.append([":derived", ["derived-p"], body])
    action = rng.choice(actions)
    if ":precondition" in action:
        at = action.index(":precondition") + 1
        action[at:at + 1] = [["and", action[at] if at < len(action) else ["and"], ["derived-p"]]]
    _require(nodes, ":derived-predicates", rng)
    return "derived predicate" + (" (negated self-reference)" if body[0] == "not" else "")


def _costs(rng: random.Random, nodes: list[Node]) -> str:
    """Action costs, sometimes ones FD rejects: negative, fractional, NaN, huge."""
    actions = _sections(nodes, ":action")
    define = next((n for n in nodes if isinstance(n, list)), None)
    if define is None or not actions:
        return "costs (no action)"
    value = rng.choice(["1", "0", "-3", "2.5", "nan", "1e400", "99999999999999999999", "x"])
    define.insert(2, [":functions", ["total-cost"], "-", "number"])
    action = rng.choice(actions)
    if ":effect" in action:
        at = action.index(":effect") + 1
        action[at:at + 1] = [["and", action[at] if at < len(action) else ["and"],
                              ["increase", ["total-cost"], value]]]
    _require(nodes, ":action-costs", rng)
    return f"action cost {value}"


def _require(nodes: list[Node], flag: str, rng: random.Random) -> None:
    """Declare the requirement, most of the time (undeclared features are a case too)."""
    if rng.random() < 0.2:
        return
    for section in _sections(nodes, ":requirements"):
        section.append(flag)
        return


STRUCTURAL: dict[str, Callable[[random.Random, list[Node]], str]] = {
    "delete-subtree": _delete_subtree, "duplicate-subtree": _duplicate_subtree,
    "swap-subtrees": _swap_subtrees, "move-subtree": _move_subtree, "undefined-name": _undefined_name,
    "nested-term": _nested_term, "empty-goal": _empty_goal, "conditional-effect": _conditional_effect,
    "derived-predicate": _derived_predicate, "costs": _costs,
}
# Which file each structural mutation is about (None: either).
_FILE_OF = {"empty-goal": "problem", "conditional-effect": "domain", "derived-predicate": "domain",
            "costs": "domain"}


def _token_mutation(rng: random.Random, text: str) -> tuple[str, str]:
    """Delete, duplicate, swap or insert one token: text that may no longer balance."""
    toks = tokens(text) or ["("]
    kind = rng.choice(["delete", "duplicate", "swap", "insert"])
    i, j = rng.randrange(len(toks)), rng.randrange(len(toks))
    if kind == "delete":
        del toks[i]
    elif kind == "duplicate":
        toks.insert(i, toks[i])
    elif kind == "swap":
        toks[i], toks[j] = toks[j], toks[i]
    else:
        toks.insert(i, rng.choice(["(", ")", ":action", "-", "?x", "and", ":goal", _fresh(rng)]))
    return " ".join(toks) + "\n", f"token {kind}"


def _garbage(rng: random.Random) -> bytes:
    return bytes(rng.randrange(256) for _ in range(rng.randrange(1, 400)))


def whole_file(rng: random.Random, text: str) -> tuple[FileInput, str, bool]:
    """A replacement for a whole file, what it is, and whether the translator must refuse it."""
    kind = rng.choice(["empty", "blank", "garbage", "truncate", "directory", "missing", "nul", "bom",
                       "crlf", "latin1", "repeat"])
    if kind == "empty":
        return b"", kind, True
    if kind == "blank":
        return b" \n\t\n", kind, True
    if kind == "garbage":
        return _garbage(rng), kind, True
    if kind == "directory":
        return DIRECTORY, kind, True
    if kind == "missing":
        return MISSING, kind, True
    if kind == "truncate":
        cut = text[:rng.randrange(len(text))] if text else ""
        return cut.encode(), f"truncate at {len(cut)}", balance(cut) != 0 or not cut.strip()
    if kind == "nul":
        at = rng.randrange(len(text) + 1)
        return (text[:at] + "\0" + text[at:]).encode(), kind, False
    if kind == "bom":
        return b"\xef\xbb\xbf" + text.encode(), kind, False
    if kind == "crlf":
        return text.replace("\n", "\r\n").encode(), kind, False
    if kind == "latin1":
        return (text + "; caf\xe9\n").encode("latin-1"), kind, False
    return (text * 2).encode(), "file repeated twice", False


def mutate(rng: random.Random, domain: str, problem: str, input_error: int) -> PddlMutation:
    """One to three mutations of the pair; `input_error` is the code unreadable PDDL must give."""
    texts = {"domain": domain, "problem": problem}
    what: list[str] = []
    replaced: dict[str, FileInput] = {}
    refused: dict[str, bool] = {}  # per replaced file: certainly not PDDL
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        roll = rng.random()
        if roll < 0.12:
            which = rng.choice(["domain", "problem"])
            data, kind, unusable = whole_file(rng, texts[which])
            replaced[which], refused[which] = data, unusable
            what.append(f"{which}: {kind}")
            continue
        if roll < 0.17:
            texts["domain"], texts["problem"] = texts["problem"], texts["domain"]
            what.append("domain and problem swapped")
            continue
        if roll < 0.27:
            symbols = _symbols(parse(texts["domain"]) or []) + _symbols(parse(texts["problem"]) or [])
            if symbols:
                old, new = rng.choice(symbols), _fresh(rng)
                scope = rng.choice([["domain"], ["problem"], ["domain", "problem"]])
                for which in scope:
                    tree = parse(texts[which])
                    if tree is not None:
                        _rename(rng, tree, old, new)
                        texts[which] = render(tree)
                what.append(f"rename {old} -> {new} in {'+'.join(scope)}")
            continue
        name = rng.choice(list(STRUCTURAL))
        which = _FILE_OF.get(name) or rng.choice(["domain", "problem"])
        tree = parse(texts[which])
        if tree is None or not _lists(tree) or roll < 0.4:
            texts[which], kind = _token_mutation(rng, texts[which])
            what.append(f"{which}: {kind}")
            continue
        what.append(f"{which}: {STRUCTURAL[name](rng, tree)}")
        texts[which] = render(tree)
    return PddlMutation(replaced.get("domain", texts["domain"].encode()),
                        replaced.get("problem", texts["problem"].encode()), what,
                        input_error if any(refused.values()) else None)
