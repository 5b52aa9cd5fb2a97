"""The registry of attack methods: name -> class, one module per method, imported on first use.

Only the method a run asks for is imported, so validating a SPEC or attacking with `random`
does not load the window machinery, and no method module needs the registry to import it.
"""

from __future__ import annotations

import importlib
from typing import Iterator, Mapping

from ..core.method import Method
from ..core.spec import Key

# name -> (module in this package, class)
_WHERE: dict[str, tuple[str, str]] = {
    "list": ("list_ops", "ListMethod"),
    "random": ("random_ops", "RandomMethod"),
    "random-plan": ("random_plan", "RandomPlanMethod"),
    "bruteforce": ("bruteforce", "BruteforceMethod"),
    "landmark": ("landmark", "LandmarkMethod"),
    "exact": ("exact", "ExactMethod"),
    "min-unsolvable": ("min_unsolvable", "MinUnsolvableMethod"),
    "window": ("window", "WindowMethod"),
}
METHOD_NAMES: tuple[str, ...] = tuple(_WHERE)
DEFAULT_METHOD = "window"


def method_class(name: str) -> type[Method]:
    """The class of method `name` (KeyError for an unknown name)."""
    module, attribute = _WHERE[name]
    cls = getattr(importlib.import_module(f".{module}", __name__), attribute)
    assert cls.name == name, (cls.name, name)
    return cls


class _Registry(Mapping[str, type[Method]]):
    """METHODS[name] imports that method's module; iterating lists names without importing."""

    def __getitem__(self, name: str) -> type[Method]:
        return method_class(name)

    def __iter__(self) -> Iterator[str]:
        return iter(METHOD_NAMES)

    def __len__(self) -> int:
        return len(METHOD_NAMES)


METHODS: Mapping[str, type[Method]] = _Registry()


def method_keys(name: str) -> tuple[Key, ...]:
    """The SPEC keys method `name` accepts besides the common ones."""
    return method_class(name).keys
