"""The translator hook and the adversary: translate once, attack the SAS task in memory, write output.sas."""

__version__ = "0.1.0"
