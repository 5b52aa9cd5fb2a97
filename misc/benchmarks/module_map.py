#! /usr/bin/env python3
"""The house in figures: folders, modules, lines, the largest module, import cycles, exit-code files.

Reads the working tree, or any git revision of it (extracted to a temporary folder), so a
refactoring can be measured before and after:

  .venv/bin/python misc/benchmarks/module_map.py [--rev REV ...]

Import cycles count imports inside functions too: a cycle broken by a local import is still one.
An "exit-code file" spells one of FD's exit codes itself (an `X_ERROR = 36` constant, a literal
`sys.exit(35)`, or a status table keyed by code numbers) instead of reading FD's returncodes.
"""

from __future__ import annotations

import argparse
import ast
import subprocess
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
# import name -> folder, as pyproject.toml's package-dir says
PACKAGES = {"adversarial_driver": "driver", "adversarial_translate": "src/translate", "maze_attack": "src/maze_attack"}
FD_CODE_NAMES = ("_ERROR", "_UNSUPPORTED", "_OUT_OF_TIME", "_OUT_OF_MEMORY")


def modules(root: Path) -> dict[str, Path]:
    """Every module of our packages under a checkout `root`, by dotted name (`__main__` excluded)."""
    found = {}
    for package, folder in PACKAGES.items():
        base = root / folder
        for path in sorted(base.rglob("*.py")):
            parts = list(path.relative_to(base).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            if parts and parts[-1] == "__main__":
                continue
            found[".".join([package, *parts])] = path
    return found


def _type_checking_only(tree: ast.Module) -> set[int]:
    skipped = set()
    for node in tree.body:
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skipped |= {id(inner) for inner in ast.walk(node)}
    return skipped


def imported_modules(name: str, path: Path, known: set[str]) -> set[str]:
    """Our modules that `name` imports anywhere (module level or in functions; not TYPE_CHECKING)."""
    base = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    tree = ast.parse(path.read_text())
    skipped = _type_checking_only(tree)
    found: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base[: len(base) - node.level + 1]
                source = ".".join(anchor + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            targets = [source] + [f"{source}.{alias.name}" for alias in node.names]
        for target in targets:
            while target and target not in known:
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


def import_graph(found: dict[str, Path]) -> dict[str, set[str]]:
    known = set(found)
    graph = {name: imported_modules(name, path, known) for name, path in found.items()}
    for name in found:  # importing a module first imports its package
        parent = name.rpartition(".")[0]
        if parent in known:
            graph[name].add(parent)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def connect(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for successor in sorted(graph.get(node, ())):
            if successor not in index:
                connect(successor)
                low[node] = min(low[node], low[successor])
            elif successor in on_stack:
                low[node] = min(low[node], index[successor])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            connect(node)
    return components


def spells_exit_codes(path: Path) -> bool:
    """Does this file write an FD exit code as a number of its own?"""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) in (
                "exit", "_exit") and node.args and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, int) and node.args[0].value not in (0, 1, 2):
            return True
        if isinstance(node, ast.Assign) and isinstance(node.value, (ast.Constant, ast.Tuple)):
            names = [t.id for t in node.targets if isinstance(t, ast.Name)]
            names += [e.id for t in node.targets if isinstance(t, ast.Tuple) for e in t.elts
                      if isinstance(e, ast.Name)]
            if any(name.endswith(FD_CODE_NAMES) for name in names):
                return True
        if isinstance(node, ast.Dict) and len(node.keys) >= 3 and all(
                isinstance(k, ast.Constant) and isinstance(k.value, int) and 0 <= k.value < 40 for k in node.keys):
            return True
    return False


def measure(root: Path) -> dict:
    found = modules(root)
    lines = {name: len(path.read_text().splitlines()) for name, path in found.items()}
    folders = {path.parent for path in found.values()}
    largest = max(lines, key=lines.get)
    translate = [name for name in found if name.startswith("adversarial_translate")]
    return {"folders": len(folders), "modules": len(found), "lines": sum(lines.values()),
            "translate_modules": len(translate),
            "largest": f"{largest} ({lines[largest]})",
            "flat_adversary_modules": sum(1 for p in found.values()
                                          if p.parent == root / "src" / "translate" / "adversary"),
            "cycles": cycles(import_graph(found)),
            "exit_code_files": sorted(n for n, p in found.items() if spells_exit_codes(p))}


def checkout(rev: str, into: Path) -> Path:
    archive = subprocess.run(["git", "-C", str(REPO), "archive", rev], capture_output=True, check=True).stdout
    with tarfile.open(fileobj=BytesIO(archive)) as tar:
        tar.extractall(into, filter="data")
    return into


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rev", nargs="*", default=[], help="git revisions to measure beside the working tree")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as temporary:
        for rev in args.rev:
            rows.append((rev, measure(checkout(rev, Path(temporary) / rev))))
        rows.append(("working tree", measure(REPO)))
    print("| tree | folders | modules | lines | largest module | modules directly in adversary/ | "
          "import cycles | other files spelling FD's exit codes |")
    print("|---|---|---|---|---|---|---|---|")
    for name, m in rows:
        print(f"| {name} | {m['folders']} | {m['modules']} | {m['lines']} | {m['largest']} | "
              f"{m['flat_adversary_modules']} | {len(m['cycles'])} | {len(m['exit_code_files'])} |")
    for name, m in rows:
        for component in m["cycles"]:
            print(f"\n{name}: cycle among {', '.join(component)}")
        if m["exit_code_files"]:
            print(f"\n{name}: exit codes spelled in {', '.join(m['exit_code_files'])}")


if __name__ == "__main__":
    main()
