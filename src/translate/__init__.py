"""The translator hook and the adversary: translate once, attack the SAS task in memory, write output.sas."""

from importlib.metadata import PackageNotFoundError as _NotInstalled, version as _version

try:
    # the one version source is pyproject.toml; the installed distribution's metadata carries it
    __version__ = _version("adversarial-downward")
except _NotInstalled:  # imported from a tree that was never installed
    __version__ = "0+unknown"
