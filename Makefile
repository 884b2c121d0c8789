# helm-cli developer tasks. Every target creates .venv first, so a fresh clone needs only Python 3.11.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
HELM_BENCHMARKS ?= ../shared/benchmarks/ipc
export HELM_BENCHMARKS

.PHONY: install install-test demo test lint types pytest bench bench-paper fmt clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

# base install: what a user of the tool needs
$(VENV)/.base: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e .
	touch $@

# test extras: pytest, hypothesis, pytest-benchmark, mypy, ruff; and the planners (the plan and
# foils tests run Fast Downward, in separate processes; they skip when it is absent)
$(VENV)/.test: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e '.[test,planners]'
	touch $@ $(VENV)/.base

# dev extras: test extras, the optional GPL planners (separate processes, via unified-planning),
# Dask's distributed and matplotlib
$(VENV)/.dev: pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $@ $(VENV)/.test $(VENV)/.base

install: $(VENV)/.dev

demo: $(VENV)/.base
	$(BIN)/helm-cli demo

lint: $(VENV)/.test
	$(BIN)/ruff check helm_cli tests benchmarks scripts
	$(BIN)/ruff format --check helm_cli tests benchmarks scripts

types: $(VENV)/.test
	$(BIN)/mypy --strict helm_cli

pytest: $(VENV)/.test
	$(BIN)/pytest

test: lint types pytest

bench: $(VENV)/.dev
	$(BIN)/pytest benchmarks --benchmark-enable --benchmark-only --benchmark-columns=min,median,mean,ops,rounds -p no:randomly
	$(MAKE) bench-paper

# the HELM paper's table (helm-cli bench --suite paper): bench-out/table.md, runs.csv/json, greedy.png
# One process: two workers on this 2-core machine slow each other's timed runs by 5-30% and make
# them noisy (README, "The table of the run below"); the whole table still takes about a minute.
bench-paper: $(VENV)/.dev
	$(BIN)/helm-cli bench --suite paper --jobs 1 --plans tests/data/plans --out bench-out

fmt: $(VENV)/.test
	$(BIN)/ruff format helm_cli tests benchmarks scripts
	$(BIN)/ruff check --fix helm_cli tests benchmarks scripts

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache .benchmarks
