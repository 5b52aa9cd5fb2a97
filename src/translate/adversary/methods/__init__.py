"""The registry of attack methods: name -> class."""

from __future__ import annotations

from ..spec import Key
from .base import Method
from .bruteforce import BruteforceMethod
from .list_ops import ListMethod
from .random_ops import RandomMethod
from .random_plan import RandomPlanMethod

METHODS: dict[str, type[Method]] = {
    cls.name: cls for cls in (ListMethod, RandomMethod, RandomPlanMethod, BruteforceMethod)
}
DEFAULT_METHOD = "bruteforce"


def method_keys() -> dict[str, tuple[Key, ...]]:
    return {name: cls.keys for name, cls in METHODS.items()}
