# The two commands of the README: `make example` (set up + main job), `make test` (the test suite).
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@

.PHONY: setup example test
setup: $(VENV)/.installed

example: setup
	$(PY) fast-downward.py --adversary k=3 \
	    examples/air-cargo/domain.pddl examples/air-cargo/p06.pddl --search "astar(lmcut())"
	@echo; echo "Attack report: adversary.json, plan: sas_plan"; cat adversary.json

test: setup
	$(PY) -m pytest -q
