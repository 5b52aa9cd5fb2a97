"""What every stage of the adversary shares: the SPEC, the time budget, the attack contract, the report."""
