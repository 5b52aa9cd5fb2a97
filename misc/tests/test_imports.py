"""The house rules of imports: no cycles, every module importable alone, plain FD runs load no adversary.

The import graph and the exit-code check are misc/benchmarks/module_map.py's, which also measures
them on older revisions.
"""

from __future__ import annotations

import json
import subprocess
import sys

from conftest import REPO

sys.path.insert(0, str(REPO / "misc" / "benchmarks"))
import module_map  # noqa: E402

PACKAGES = tuple(module_map.PACKAGES)


def test_cycle_finder_finds_a_cycle():
    assert module_map.cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert module_map.cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles():
    """Imports inside functions count: a cycle broken by a local import is still a cycle."""
    assert module_map.cycles(module_map.import_graph(module_map.modules(REPO))) == []


def test_every_module_imports_alone():
    """Each module in a fresh state of our packages, so no module relies on another being loaded first."""
    names = sorted(module_map.modules(REPO))
    script = f"""
import importlib, json, sys
failed = {{}}
for name in {names!r}:
    for loaded in [m for m in sys.modules if m.split('.')[0] in {PACKAGES!r}]:
        del sys.modules[loaded]
    try:
        importlib.import_module(name)
    except Exception as error:
        failed[name] = f"{{type(error).__name__}}: {{error}}"
print(json.dumps(failed))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1]) == {}


def test_plain_driver_loads_no_adversary():
    script = """
import sys
from adversarial_driver import arguments, main
fd_argv, options = arguments.split_adversary_args(["--alias", "lama-first", "d.pddl", "p.pddl"])
assert options is None
print(sorted(m for m in sys.modules if m.startswith("adversarial_translate.adversary")))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_exit_codes_are_written_in_one_module(tmp_path):
    """FD's codes are read from its returncodes module by errors.py; no other module spells one."""
    found = module_map.modules(REPO)
    assert "adversarial_translate.errors" in found
    assert [name for name, path in found.items() if module_map.spells_exit_codes(path)] == []
    spelled = tmp_path / "spelled.py"
    spelled.write_text("import sys\nDRIVER_INPUT_ERROR = 36\n")
    assert module_map.spells_exit_codes(spelled)
