"""The registry of attack methods: name -> class."""

from __future__ import annotations

from ..core.spec import Key
from ..core.method import Method
from .bruteforce import BruteforceMethod
from .exact import ExactMethod
from .landmark import LandmarkMethod
from .list_ops import ListMethod
from .random_ops import RandomMethod
from .min_unsolvable import MinUnsolvableMethod
from .random_plan import RandomPlanMethod
from .window import WindowMethod

METHODS: dict[str, type[Method]] = {
    cls.name: cls for cls in (ListMethod, RandomMethod, RandomPlanMethod, BruteforceMethod,
                              LandmarkMethod, ExactMethod, MinUnsolvableMethod, WindowMethod)
}
DEFAULT_METHOD = "window"


def method_keys() -> dict[str, tuple[Key, ...]]:
    return {name: cls.keys for name, cls in METHODS.items()}
