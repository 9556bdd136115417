PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TESTSTAMP := $(VENV)/.installed-test
DOCSTAMP := $(VENV)/.installed-docs

.PHONY: demo test docs bench clean venv

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -e .
	touch $@

$(TESTSTAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -e '.[test]'
	touch $@ $(STAMP) $(DOCSTAMP)

$(DOCSTAMP): $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -e '.[docs]'
	touch $@ $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	MPLBACKEND=agg $(BIN)/crease furrow --out runs/demo

test: $(TESTSTAMP)
	MPLBACKEND=agg $(BIN)/python -m pytest

# the site, from docs/ and the docstrings, into site/; --strict: any warning fails the build
docs: $(DOCSTAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/python -m mkdocs build --strict --site-dir site

bench: $(STAMP)
	MPLBACKEND=agg $(BIN)/python benchmarks/run.py --out benchmarks/results.json

clean:
	rm -rf $(VENV) runs build site src/*.egg-info
