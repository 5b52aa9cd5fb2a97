"""Online attacks: the agent executes its plan step by step and the adversary removes units as it goes.

`mode=online` turns FD's search step into an execution loop (loop.py): the agent (FD with the
user's search options) plans, applies its plan one operator at a time on the SAS task (world.py),
and re-plans from the state it stands in whenever the operator it is about to apply has been
removed. Before each step the adversary (adversary.py) may spend budget on removal units; its
threat model (prediction.py) says what it knows of the agent.
"""
