"""The FD-facing driver: FD 26.06's own driver, plus the `--adversary` options."""
