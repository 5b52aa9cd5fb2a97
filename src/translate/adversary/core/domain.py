"""What a window table must know about a PDDL domain: its name, constants and two hashes.

`schema_hash` covers types, predicates and action schemas (parsed, so formatting and comments
do not matter), not the domain's name. `signature_hash` covers only types and predicates, the
vocabulary windows are written in: some IPC domains (airport, openstacks) compile every instance
into its own domain file with instance-specific action schemas but the same predicates, and a
table built on one instance is still meaningful on another.

The constants that are never renamed in windows are the declared constants that the action
schemas mention: those have a fixed role. Declared constants the schemas never mention are just
objects (IPC files sometimes declare every object as a constant).
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
from dataclasses import dataclass
from pathlib import Path

from fast_downward.translate.pddl_parser import pddl_file

from ...errors import DomainError


@dataclass(frozen=True)
class DomainInfo:
    name: str
    constants: frozenset[str]
    schema_hash: str
    signature_hash: str

    def as_json(self) -> dict:
        return {"name": self.name, "schema_hash": self.schema_hash,
                "signature_hash": self.signature_hash, "constants": sorted(self.constants)}


def _symbols(nested) -> set[str]:
    if isinstance(nested, str):
        return {nested.lower()}
    return set().union(*(_symbols(item) for item in nested)) if nested else set()


def _digest(parts: list) -> str:
    text = json.dumps(sorted(json.dumps(part) for part in parts))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _untyped(items: list) -> list[str]:
    """Object names of a typed list `a b - t c`: drop `-` and the type after it."""
    names, skip = [], False
    for item in items:
        if skip:
            skip = False
        elif item == "-":
            skip = True
        elif isinstance(item, str):
            names.append(item.lower())
    return names


def _first_line(what: object) -> str:
    lines = str(what).strip().splitlines()
    return lines[0] if lines else f"{type(what).__name__} (the file is empty or cut short)"


def read_domain(path: str | Path) -> DomainInfo:
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            nested = pddl_file.parse_pddl_file("domain", str(path))
    except SystemExit as error:
        raise DomainError(f"cannot parse domain {path}: {_first_line(error.code)}") from None
    except Exception as error:  # the parser's own ParseError and malformed lists
        raise DomainError(f"cannot parse domain {path}: {_first_line(error)}") from None
    if not isinstance(nested, list) or len(nested) < 2 or nested[0] != "define":
        raise DomainError(f"{path} is not a PDDL domain (no define)")
    header = nested[1]
    if not (isinstance(header, list) and len(header) == 2 and header[0] == "domain"):
        raise DomainError(f"{path} is not a PDDL domain (no (domain NAME))")
    name = str(header[1]).lower()
    declared: list[str] = []
    signature, schemas = [], []
    for section in nested[2:]:
        if not isinstance(section, list) or not section:
            continue
        keyword = section[0]
        if keyword == ":constants":
            declared = _untyped(section[1:])
        elif keyword in (":predicates", ":types", ":functions"):
            signature.append(section)
        elif keyword in (":action", ":derived"):
            schemas.append(section)
    mentioned = _symbols(schemas)
    constants = sorted(c for c in declared if c in mentioned)
    return DomainInfo(name, frozenset(constants), _digest(signature + schemas + [constants]),
                      _digest(signature))


def domain_info(path: str | Path) -> DomainInfo | None:
    """The domain's name, constants and schema hashes for window tables; None if they cannot be read
    (FD's own parser then says what is wrong with the file)."""
    try:
        return read_domain(path)
    except DomainError:
        return None
