"""The translator hook and the adversary: translate once, attack the SAS task in memory, write output.sas."""

from __future__ import annotations

from functools import lru_cache


@lru_cache(maxsize=1)
def version() -> str:
    """This distribution's version: pyproject.toml is the one source, the installed metadata carries it.
    Looked up on first use, not at import: importlib.metadata takes about 60 ms to import, a tenth of a
    whole frontier on a small Stackelberg task."""
    from importlib.metadata import PackageNotFoundError, version as installed_version
    try:
        return installed_version("adversarial-downward")
    except PackageNotFoundError:  # imported from a tree that was never installed
        return "0+unknown"


def __getattr__(name: str) -> str:
    """`__version__`, looked up when asked for (version())."""
    if name == "__version__":
        return version()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
