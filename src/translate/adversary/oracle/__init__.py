"""Fast Downward as an oracle: the task rendered once, FD's search binary on modified copies, planners."""
