# The two commands of the README: `make example` (set up + main job), `make test` (the test suite).
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python

# setup.py builds the C++ heuristics (src/search/) with CMake: a change there reinstalls
$(VENV)/.installed: pyproject.toml setup.py $(wildcard src/search/*.cc src/search/*.h src/search/CMakeLists.txt)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@

.PHONY: setup example test
setup: $(VENV)/.installed

example: setup
	$(PY) fast-downward.py --adversary k=2 \
	    examples/air-cargo/domain.pddl examples/air-cargo/p06.pddl --search "astar(lmcut())"
	@echo; echo "Attack report: adversary.json, plan: sas_plan"; cat adversary.json

test: setup
	$(PY) -m pytest -q
