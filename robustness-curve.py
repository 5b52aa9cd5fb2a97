#! /usr/bin/env python3
"""Optimal plan cost after the best k operator removals, k = 0..K, and the fewest removals to unsolvability."""

from adversarial_translate.commands.robustness_curve import main

if __name__ == "__main__":
    main()
