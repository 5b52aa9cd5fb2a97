"""Online window attack on a D* Lite agent in grid mazes (paper section "D*Lite", Appendix C)."""


def __getattr__(name: str) -> str:
    """`__version__`: the one version, pyproject.toml's (adversarial_translate.version())."""
    if name == "__version__":
        from adversarial_translate import version
        return version()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
