# tailright — the two-command quick start is `make demo` and `make test`.
#
# Every target that needs Python creates (or updates) the virtualenv $(VENV) itself,
# from python3.11 or python3 on PATH, and installs tailright with its dev, dask, plot, optimize, sensitivity, calibrate and 3d extras.
# The install is redone only when pyproject.toml or setup.py changes (stamp file).
# Override the venv location with `make test VENV=/tmp/venv-check`.

VENV        ?= .venv
PYTHON_BASE ?= $(shell command -v python3.11 2>/dev/null || command -v python3 2>/dev/null)
PY          := $(VENV)/bin/python
STAMP       := $(VENV)/.tailright-installed
PIP_FLAGS   ?= --disable-pip-version-check --quiet

.PHONY: demo test lint tables check-tables bench docs clean venv

venv: $(STAMP)

$(PY):
	@test -n "$(PYTHON_BASE)" || { echo "error: need python3.11 (or python3 >= 3.11) on PATH" >&2; exit 1; }
	$(PYTHON_BASE) -m venv $(VENV)

$(STAMP): pyproject.toml setup.py | $(PY)
	@echo "== installing tailright and its extras into $(VENV) (pip; a few minutes on a fresh machine)"
	$(PY) -m pip install $(PIP_FLAGS) --upgrade pip
	$(PY) -m pip install $(PIP_FLAGS) -e ".[dev,dask,plot,optimize,sensitivity,calibrate,3d]"
	@echo "== compiling the solver once into numba's cache (2-4 minutes of CPU on a fresh machine; later runs load it)"
	$(PY) -m tailright.physics.warm
	@touch $(STAMP)

## demo: the main job: the paper's Fig. 6b sweep (terrestrial righting time vs tail length and mu)
demo: $(STAMP)
	@$(PY) -m tailright.physics.warm  # a no-op (a second) unless the sources changed since the install compiled them
	@echo "== the Fig. 6b sweep: 30 points, about a second"
	$(VENV)/bin/tailright sweep sweeps/fig6b.yaml --out build/demo/fig6b.parquet --force
	@echo "demo table: build/demo/fig6b.parquet (see: $(VENV)/bin/tailright table info build/demo/fig6b.parquet)"

## test: the whole test suite (slow tests included), on $(TEST_JOBS) pytest-xdist workers (auto: one per CPU core;
##       TEST_JOBS=0 runs it in one process). The solver is compiled into numba's cache first, in one process (a
##       no-op, a second, unless the sources changed since the install compiled them), so that the workers start on
##       a full cache instead of compiling the same functions side by side; a test file runs on one worker
##       (--dist loadfile: its module fixtures are made once, a kernel it compiles is compiled once).
TEST_JOBS ?= auto
test: $(STAMP)
	$(PY) -m tailright.physics.warm
	$(PY) -m pytest -n $(TEST_JOBS) --dist loadfile

## lint: ruff over the sources, tests and benchmarks: the lint rules (complexity included) and the formatting
##       (ruff format --check); then mypy over src/tailright (its settings: pyproject.toml's [tool.mypy])
lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks
	$(PY) -m ruff format --check src tests benchmarks
	$(PY) -m mypy

## tables: regenerate the paper's tables from sweeps/*.yaml into $(TABLES_DIR) (TABLES_DIR=sweeps updates the committed ones)
##         and, from those tables, the reproduction report $(REPORT_DIR)/README.md + PNGs (fails on an unexpected `fail` row)
TABLES_DIR ?= build/tables
REPORT_DIR ?= report
SWEEP_SPECS := $(wildcard sweeps/*.yaml)
tables: $(STAMP)
	@mkdir -p $(TABLES_DIR)
	@set -e; for spec in $(SWEEP_SPECS); do \
	  name=$$(basename $$spec .yaml); \
	  $(VENV)/bin/tailright sweep $$spec --out $(TABLES_DIR)/$$name.parquet --force; \
	done
	$(VENV)/bin/tailright reproduce --out $(REPORT_DIR) --tables $(TABLES_DIR)

## check-tables: compare the regenerated tables in $(TABLES_DIR) with the committed sweeps/*.parquet
check-tables: $(STAMP)
	$(VENV)/bin/tailright table check $(TABLES_DIR) sweeps

## bench: throughput, sweep wall time, memory, start-up, fast-vs-reference accuracy -> benchmarks/results.json
bench: $(STAMP)
	$(PY) benchmarks/bench.py $(if $(QUICK),--quick,)

## docs: the documentation site (MkDocs + Material + mkdocstrings) into build/docs/ (--strict: any warning fails);
##       installs the docs extra into $(VENV) first. Open build/docs/index.html.
DOCS_STAMP := $(VENV)/.tailright-docs-installed
$(DOCS_STAMP): pyproject.toml setup.py $(STAMP)
	$(PY) -m pip install $(PIP_FLAGS) -e ".[docs]"
	@touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)
	NO_MKDOCS_2_WARNING=1 $(VENV)/bin/mkdocs build --strict --clean --site-dir build/docs
	@echo "docs: build/docs/index.html"

## clean: build and test leftovers (keeps the virtualenv; `rm -rf .venv` for that)
clean:
	rm -rf build dist .pytest_cache .ruff_cache .hypothesis src/*.egg-info
	find . -name __pycache__ -type d -prune -not -path "./$(VENV)/*" -exec rm -rf {} +
