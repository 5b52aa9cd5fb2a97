"""Online window attack on a D* Lite agent in grid mazes (paper section "D*Lite", Appendix C)."""

from adversarial_translate import __version__ as __version__  # one version: pyproject.toml
