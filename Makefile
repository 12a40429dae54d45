# One entry point. Every target that runs code first makes sure .venv exists.
PY ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
SEED ?= 0
EPISODES ?= 20
NET ?=
POLICY ?= rl

.PHONY: setup test test-fast demo train bench tables scenario serve cosim lint clean

$(STAMP): pyproject.toml
	@command -v $(PY) >/dev/null 2>&1 || { echo "$(PY) not found: install Python 3.11 (apt-get install python3.11 python3.11-venv)"; exit 1; }
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

setup: $(STAMP)

test: setup
	$(BIN)/python -m pytest -q

test-fast: setup
	$(BIN)/python -m pytest -q -m "not slow"

lint: setup
	$(BIN)/ruff check agent service sumo_scenarios tests
	$(BIN)/ruff format --check agent service sumo_scenarios tests

demo: setup
	$(BIN)/freeway table1 --episodes $(EPISODES) --seed $(SEED) --policies rl,keep --out runs/demo

train: setup
	$(BIN)/freeway train --sim freeway --seed $(SEED) --out models/freeway

clean:
	rm -rf runs .pytest_cache
