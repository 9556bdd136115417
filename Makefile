PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TESTSTAMP := $(VENV)/.installed-test

.PHONY: demo test bench clean venv

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -e .
	touch $@

$(TESTSTAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -e '.[test]'
	touch $@ $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	MPLBACKEND=agg $(BIN)/crease furrow --out runs/demo

test: $(TESTSTAMP)
	MPLBACKEND=agg $(BIN)/python -m pytest

bench: $(STAMP)
	MPLBACKEND=agg $(BIN)/python benchmarks/run.py --out benchmarks/results.json

clean:
	rm -rf $(VENV) runs build src/*.egg-info
