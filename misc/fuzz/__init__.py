"""A seeded mutation fuzzer for the front doors of adversarial-downward.

Every case is derived from (seed, index) alone, so `run.py --case SEED-INDEX` rebuilds and reruns
one case exactly. Modules: `pddl_mutators` and `value_mutators` make inputs, `targets` turns them
into runs of the real entry points, `execute` runs them (forked in-process or as subprocesses),
`invariants` judges a run, `runner` loops, summarizes and saves reproducers, `run` is the command.
"""
