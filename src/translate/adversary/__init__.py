"""The adversary: methods that choose up to k grounded operators to remove from a SAS task.

Every method implements `methods.base.Method`; they share the pieces in this package:
the SAS text renderer, the search oracle (FD's binary on modified tasks), the time budget.
"""
