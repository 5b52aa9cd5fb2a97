"""Online window attack on a D* Lite agent in grid mazes (paper section "D*Lite", Appendix C)."""

__version__ = "0.1.0"
