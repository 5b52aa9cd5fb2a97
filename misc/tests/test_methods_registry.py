"""The method registry: lazy imports, and the README's method table saying what each method accepts."""

from __future__ import annotations

import re
import subprocess
import sys

from adversarial_translate.adversary.methods import METHOD_NAMES, METHODS, method_class
from adversarial_translate.adversary.oracle.session import PLANNING_KEYS
from conftest import REPO


def test_registry_names_its_classes():
    assert list(METHODS) == list(METHOD_NAMES)
    for name in METHOD_NAMES:
        assert method_class(name).name == name


def test_a_run_imports_only_its_method():
    script = """
import sys
from adversarial_translate.adversary.attack import parse
parse("k=1,method=random")
from adversarial_translate.adversary.methods import _WHERE
method_modules = {module for module, _ in _WHERE.values()}
print(sorted(m.rsplit('.', 1)[1] for m in sys.modules
             if m.startswith('adversarial_translate.adversary.methods.') and m.rsplit('.', 1)[1] in method_modules))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "['random_ops']"


def readme_method_keys() -> dict[str, set[str]]:
    """Method -> keys, from the README's method table (`planner keys` stands for PLANNING_KEYS)."""
    rows = {}
    for line in (REPO / "README.md").read_text().splitlines():
        cells = [cell.strip() for cell in re.split(r"(?<!\\)\|", line)]
        if len(cells) != 5 or not cells[1].startswith("`"):
            continue
        name = cells[1].split("`")[1]
        if name in METHOD_NAMES:
            keys = set(re.findall(r"`([a-z-]+)`", cells[3]))
            if "planner keys" in cells[3]:
                keys |= {key.name for key in PLANNING_KEYS}
            rows[name] = keys
    return rows


def test_readme_lists_exactly_the_keys_each_method_accepts():
    documented = readme_method_keys()
    assert set(documented) == set(METHOD_NAMES)
    for name in METHOD_NAMES:
        accepted = {key.name for key in method_class(name).keys}
        assert documented[name] == accepted, name
