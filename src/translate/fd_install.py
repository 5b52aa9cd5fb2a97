"""Where the Fast Downward installation from PyPI lives (driver package, search binary, version).

`import up_fast_downward` needs unified_planning, which is not a declared dependency of
that package, so we locate it with importlib and load FD's driver package under its own name.
"""

from __future__ import annotations

import importlib.util
import sys
from functools import lru_cache
from pathlib import Path
from types import ModuleType

FD_DRIVER_MODULE = "fd_driver"


class FastDownwardNotFound(RuntimeError):
    pass


@lru_cache(maxsize=1)
def downward_root() -> Path:
    """The `downward` folder of up_fast_downward: driver/, builds/release/bin/downward."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise FastDownwardNotFound(
            "Fast Downward not found: install up-fast-downward==1.0.0 (see README)")
    root = Path(list(spec.submodule_search_locations)[0]) / "downward"
    if not (root / "driver" / "main.py").exists():
        raise FastDownwardNotFound(f"Fast Downward driver missing under {root}")
    return root


def search_binary(build: str = "release") -> Path:
    """Path of FD's search executable for a build name or a build directory."""
    candidate = Path(build)
    for path in (candidate / "downward", downward_root() / "builds" / build / "bin" / "downward"):
        if path.is_file():
            return path
    raise FastDownwardNotFound(f"Fast Downward search binary not found for build {build!r}")


def load_driver() -> ModuleType:
    """Import FD's driver package as `fd_driver` (its modules import each other relatively)."""
    if FD_DRIVER_MODULE in sys.modules:
        return sys.modules[FD_DRIVER_MODULE]
    init = downward_root() / "driver" / "__init__.py"
    spec = importlib.util.spec_from_file_location(
        FD_DRIVER_MODULE, init, submodule_search_locations=[str(init.parent)])
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[FD_DRIVER_MODULE] = module
    spec.loader.exec_module(module)
    return module


def driver_module(name: str) -> ModuleType:
    """One module of FD's driver, e.g. `driver_module("returncodes")`."""
    load_driver()
    return importlib.import_module(f"{FD_DRIVER_MODULE}.{name}")


def fd_version() -> str:
    return str(load_driver().__version__)


def alias_search_options(alias: str) -> list[str]:
    """The search component options of one of FD's aliases (e.g. lama-first)."""
    aliases = driver_module("aliases").ALIASES
    if alias not in aliases:
        raise KeyError(alias)
    return list(aliases[alias])
