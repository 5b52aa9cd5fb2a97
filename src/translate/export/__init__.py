"""The attacked task for any planner: PDDL export, robustness suites, the Unified Planning compiler."""
