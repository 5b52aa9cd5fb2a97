#!/usr/bin/env python3
"""Run the maze attack command from a checkout: ./maze-attack.py experiment ...

Uses the repository's .venv interpreter when the current one lacks matplotlib (needed for PNGs).
"""
import importlib.util
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
VENV_PY = os.path.join(HERE, ".venv", "bin", "python")
if importlib.util.find_spec("matplotlib") is None and os.path.exists(VENV_PY) \
        and os.path.realpath(sys.prefix) != os.path.realpath(os.path.join(HERE, ".venv")):
    os.execv(VENV_PY, [VENV_PY, os.path.abspath(__file__), *sys.argv[1:]])
sys.path.insert(0, os.path.join(HERE, "src"))

from maze_attack.cli import main  # noqa: E402

main()
