#!/usr/bin/env bash
# Installs the package the way a user does, and measures what that user has to read.
#
# Builds the sdist from this tree, installs it into a fresh venv in a temp folder outside the tree,
# prints the lines of `pip install` output and those containing "warning" (and the same for a wheel
# built from the unpacked sdist, where pip shows setuptools' own warnings), then, from another folder
# outside the tree, runs the README example through the installed console script and checks
# that adversary.json was written and that the C++ heuristics library loads. Exits non-zero if any
# step fails (warnings count as a failure: the install is meant to print none).
#
#   bash misc/benchmarks/install_check.sh        # PYTHON=python3.12 to pick the interpreter
#   KEEP=1 bash misc/benchmarks/install_check.sh # keep the temp folder (its path is printed)
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
PYTHON=${PYTHON:-python3}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/adversarial-install-check.XXXXXX")
if [[ "${KEEP:-0}" == 1 ]]; then
    echo "temp folder: $WORK (kept)"
else
    trap 'rm -rf "$WORK"' EXIT
fi
case "$WORK/" in "$REPO"/*) echo "temp folder $WORK is inside the tree; set TMPDIR elsewhere" >&2; exit 2 ;; esac

# a user's shell has none of the tree on its import path, and no switch forcing the Python heuristics
unset PYTHONPATH ADVERSARY_NATIVE

failures=()
fail() { failures+=("$1"); echo "FAIL: $1"; }

# 1. the sdist, built by `build` from a venv of its own (the tree's .venv is not assumed)
"$PYTHON" -m venv "$WORK/tools"
"$WORK/tools/bin/python" -m pip install --quiet --upgrade pip build
"$WORK/tools/bin/python" -m build --sdist --outdir "$WORK/dist" "$REPO" > "$WORK/sdist.log" 2>&1 \
    || { tail -n 30 "$WORK/sdist.log"; echo "FAIL: python -m build --sdist" >&2; exit 1; }
sdist=$(ls "$WORK"/dist/*.tar.gz)
tar tzf "$sdist" > "$WORK/sdist-files.txt"  # listed once: `tar | grep -q` would fail on SIGPIPE
echo "sdist: $(basename "$sdist") ($(grep -vc '/$' "$WORK/sdist-files.txt") files)"
top=$(basename "$sdist" .tar.gz)
for wanted in LICENSE README.md setup.py examples/air-cargo/domain.pddl examples/air-cargo/p06.pddl \
        src/search/CMakeLists.txt src/search/README.md builds/README.md src/maze_attack/README.md \
        src/translate/tables/README.md src/translate/tables/air-cargo.json; do
    grep -qx "$top/$wanted" "$WORK/sdist-files.txt" || fail "the sdist lacks $wanted"
done

# 2. a fresh venv outside the tree, with a current pip (its upgrade is not counted), then the sdist
"$PYTHON" -m venv "$WORK/venv"
"$WORK/venv/bin/python" -m pip install --quiet --upgrade pip
echo "$("$WORK/venv/bin/python" -m pip --version | cut -d' ' -f1-2), $("$WORK/venv/bin/python" --version)"
start=$SECONDS
if ! (cd "$WORK" && "$WORK/venv/bin/python" -m pip install "$sdist") > "$WORK/pip-install.log" 2>&1; then
    tail -n 40 "$WORK/pip-install.log"
    echo "FAIL: pip install of the sdist" >&2
    exit 1
fi
lines=$(wc -l < "$WORK/pip-install.log")
warnings=$(grep -ci warning "$WORK/pip-install.log" || true)
echo "pip install: ${lines} lines of output, ${warnings} containing \"warning\" ($((SECONDS - start)) s)"
if (( warnings > 0 )); then
    grep -i warning "$WORK/pip-install.log" | sed 's/^/    /'
    fail "pip install printed ${warnings} warning lines"
fi
grep -q "Building wheel for adversarial-downward" "$WORK/pip-install.log" \
    || fail "pip did not build the package from the sdist (a cached wheel?)"

# pip shows a build backend's warnings only for a project in a local folder (`pip install .`), never
# for an sdist: build the wheel once more from the unpacked sdist to count what setuptools says there
mkdir "$WORK/unpacked"
tar xzf "$sdist" -C "$WORK/unpacked"
(cd "$WORK" && "$WORK/venv/bin/python" -m pip wheel --no-deps -w "$WORK/wheel" "$WORK/unpacked/$top") \
    > "$WORK/pip-wheel.log" 2>&1 || { tail -n 40 "$WORK/pip-wheel.log"; fail "pip wheel of the unpacked sdist"; }
backend_warnings=$(grep -ci warning "$WORK/pip-wheel.log" || true)
echo "pip wheel of the unpacked sdist: $(wc -l < "$WORK/pip-wheel.log") lines, ${backend_warnings} containing \"warning\""
if (( backend_warnings > 0 )); then
    grep -i warning "$WORK/pip-wheel.log" | sed 's/^/    /'
    fail "building the wheel printed ${backend_warnings} warning lines"
fi
echo "wheel: $(cd "$WORK/wheel" 2>/dev/null && ls -- *.whl || echo none)"

# 3. the README example through the installed console script, from a folder outside the tree
mkdir "$WORK/run"
cd "$WORK/run"
status=0
"$WORK/venv/bin/adversarial-fast-downward" --adversary k=2 \
    "$REPO/examples/air-cargo/domain.pddl" "$REPO/examples/air-cargo/p06.pddl" \
    --search "astar(lmcut())" > example.log 2>&1 || status=$?
echo "example: exit code $status"
grep -E '^Adversary removed operator [0-9]+:|Plan cost:' example.log | sed 's/^/    /' || true
(( status == 0 )) || { tail -n 20 example.log; fail "the example exited with $status"; }
if [[ -s adversary.json ]]; then
    echo "adversary.json: yes"
else
    fail "the example wrote no adversary.json"
fi

# 4. the C++ library: loaded explicitly (the example may answer by a certified cut without it)
if "$WORK/venv/bin/python" - <<'EOF'
import adversarial_translate
from adversarial_translate.adversary.windows import native_heuristics as native

lib = native.load()
print(f"adversarial_translate {adversarial_translate.__version__} from {adversarial_translate.__file__}")
print("native heuristics:", "yes" if lib is not None else "no", f"({lib._name if lib else native.load_error()})")
raise SystemExit(0 if lib is not None else 1)
EOF
then :; else fail "the C++ heuristics library does not load"; fi

if (( ${#failures[@]} )); then
    echo "install check: ${#failures[@]} failure(s)"
    exit 1
fi
echo "install check: ok"
