"""The window heuristic's machinery: the task view and search, windows and their canonical form, tables."""
