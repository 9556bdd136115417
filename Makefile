PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TESTSTAMP := $(VENV)/.installed-test
DOCSTAMP := $(VENV)/.installed-docs

.PHONY: demo test docs docs-figures bench clean venv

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

# the paper in one command, on coarse meshes (175-215 s on 2 cores alone, 8-13 minutes shared); a rerun skips finished stages
demo: $(STAMP)
	MPLBACKEND=agg $(BIN)/crease reproduce --quick --out runs/demo
	@echo "report: $(CURDIR)/runs/demo/report.html (open it in a browser; figures in runs/demo/figures/)"

test: $(TESTSTAMP)
	MPLBACKEND=agg $(BIN)/python -m pytest -n 2 --dist loadgroup

# the site, from docs/ and the docstrings, into site/; --strict: any warning fails the build
docs: $(DOCSTAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/python -m mkdocs build --strict --site-dir site

# the figures in docs/figures/ and the report in docs/reports/, remade from the runs the pages show
# (about 18 minutes on 2 cores, the surface-tension study's 13 minutes on one worker, the wall-tension and PDMS furrow studies' 5 each)
DOCRUNS := runs/docs
docs-figures: $(STAMP)
	MPLBACKEND=agg $(BIN)/crease theory exponents --stretch 0.8 --out $(DOCRUNS)/exponents
	MPLBACKEND=agg $(BIN)/crease theory similarity --a 1.0 --out $(DOCRUNS)/similarity
	MPLBACKEND=agg $(BIN)/crease synth shadowgraph --out $(DOCRUNS)/synth-sg
	MPLBACKEND=agg $(BIN)/crease analyze shadowgraph $(DOCRUNS)/synth-sg/shadowgraph.tif --scale 10 --ell 2.4 \
		--out $(DOCRUNS)/exp-sg --no-progress
	MPLBACKEND=agg $(BIN)/crease fold --out $(DOCRUNS)/fold --no-progress
	MPLBACKEND=agg $(BIN)/crease fold --stretch-range 0.626 0.646 6 --cusp-size 1e-2 --tip-size 1e-3 \
		--out $(DOCRUNS)/fold-branch --no-progress
	MPLBACKEND=agg $(BIN)/crease furrow --preset sharpening --radius 4.8 --surface-tension 0.0192 \
		--wall-tension 0.2 --control tip --out $(DOCRUNS)/furrow-pdms --no-progress
	cp $(DOCRUNS)/exponents/figures/determinant.png docs/figures/determinant.png
	cp $(DOCRUNS)/similarity/figures/similarity.png docs/figures/similarity.png
	cp $(DOCRUNS)/exp-sg/figures/laws.png docs/figures/experiment-laws.png
	cp $(DOCRUNS)/exp-sg/figures/profiles.png docs/figures/experiment-profiles.png
	cp $(DOCRUNS)/fold/figures/crease.png docs/figures/crease.png
	cp $(DOCRUNS)/fold-branch/figures/branch.png docs/figures/crease-branch.png
	cp $(DOCRUNS)/furrow-pdms/figures/tip_stretch.png docs/figures/furrow-tip-stretch.png
	cp $(DOCRUNS)/furrow-pdms/figures/curvature.png docs/figures/furrow-curvature.png
	cp $(DOCRUNS)/furrow-pdms/figures/profiles.png docs/figures/furrow-profiles.png
	MPLBACKEND=agg $(BIN)/crease study examples/surface_tension_map.toml --out $(DOCRUNS)/surface-tension-map \
		--no-progress
	MPLBACKEND=agg $(BIN)/python examples/surface_tension_map.py $(DOCRUNS)/surface-tension-map \
		docs/figures/surface-tension.png
	MPLBACKEND=agg $(BIN)/crease study examples/wall_tension_threshold.toml --out $(DOCRUNS)/wall-tension-threshold \
		--no-progress
	MPLBACKEND=agg $(BIN)/python examples/wall_tension_threshold.py $(DOCRUNS)/wall-tension-threshold \
		docs/figures/wall-tension-threshold.png
	MPLBACKEND=agg $(BIN)/crease study examples/furrow_map_pdms.toml --out $(DOCRUNS)/furrow-map-pdms --no-progress
	MPLBACKEND=agg $(BIN)/python examples/furrow_map_pdms.py $(DOCRUNS)/furrow-map-pdms \
		docs/figures/furrow-map-pdms.png
	MPLBACKEND=agg $(BIN)/crease study examples/adhesion_map.toml --out $(DOCRUNS)/adhesion-map --no-progress
	MPLBACKEND=agg $(BIN)/python -c "from crease.plots.adhesion import adhesion_figure; \
		adhesion_figure('$(DOCRUNS)/adhesion-map', 'docs/figures/adhesion.png')"
	MPLBACKEND=agg $(BIN)/crease reproduce --quick --out $(DOCRUNS)/reproduce --no-progress
	cp $(DOCRUNS)/reproduce/figures/headline.png docs/figures/reproduce-headline.png
	cp $(DOCRUNS)/reproduce/report.html docs/reports/reproduce-quick.html
	@echo "the table for docs/results.md and README.md:"
	@$(BIN)/python -c "import json, sys; from crease.reproduce.laws import Row; from crease.reproduce.report \
		import markdown_table; print(markdown_table([Row(**r) for r in json.load(open(sys.argv[1]))['table']]))" \
		$(DOCRUNS)/reproduce/summary.json

# every benchmark in its own processes (benchmarks/*.py) into benchmarks/results.json; the comparison
# with the plain scikit-fem baseline runs when CREASE_PEER_BASELINE names its solve.py (it installs
# scikit-fem into its own venv, CREASE_PEER_VENV, default ~/.cache/crease-bench/skfem-venv)
bench: $(STAMP)
	MPLBACKEND=agg $(BIN)/python benchmarks/run.py --out benchmarks/results.json

clean:
	rm -rf $(VENV) runs build site src/*.egg-info
