#! /usr/bin/env python3
"""Attacked copies of benchmark suites, as PDDL in downward-benchmarks layout, for any planner."""

from adversarial_translate.commands.make_robustness_suite import main

if __name__ == "__main__":
    main()
