# tailright — the two-command quick start is `make demo` and `make test`.
#
# Every target that needs Python creates (or updates) the virtualenv $(VENV) itself,
# from python3.11 or python3 on PATH, and installs tailright with its dev extras.
# The install is redone only when pyproject.toml or setup.py changes (stamp file).
# Override the venv location with `make test VENV=/tmp/venv-check`.

VENV        ?= .venv
PYTHON_BASE ?= $(shell command -v python3.11 2>/dev/null || command -v python3 2>/dev/null)
PY          := $(VENV)/bin/python
STAMP       := $(VENV)/.tailright-installed
PIP_FLAGS   ?= --disable-pip-version-check --quiet

.PHONY: demo test lint tables bench clean venv

venv: $(STAMP)

$(PY):
	@test -n "$(PYTHON_BASE)" || { echo "error: need python3.11 (or python3 >= 3.11) on PATH" >&2; exit 1; }
	$(PYTHON_BASE) -m venv $(VENV)

$(STAMP): pyproject.toml setup.py | $(PY)
	$(PY) -m pip install $(PIP_FLAGS) --upgrade pip
	$(PY) -m pip install $(PIP_FLAGS) -e ".[dev]"
	@touch $(STAMP)

## demo: the main job (until `tailright sweep` lands, issue 5: show the paper's robot)
demo: $(STAMP)
	$(VENV)/bin/tailright profiles show velociroach

## test: the whole test suite (slow tests included)
test: $(STAMP)
	$(PY) -m pytest

## lint: ruff over the sources and tests
lint: $(STAMP)
	$(PY) -m ruff check src tests

## tables: regenerate the paper's tables (issue 5)
tables:
	@echo "make tables: not yet implemented (issue 5: tailright sweep and the paper's sweeps/); nothing to do."

## bench: benchmarks (issue 3 / the performance issue)
bench:
	@echo "make bench: not yet implemented (benchmarks/ arrive with the solver issues); nothing to do."

## clean: build and test leftovers (keeps the virtualenv; `rm -rf .venv` for that)
clean:
	rm -rf build dist .pytest_cache .ruff_cache .hypothesis src/*.egg-info
	find . -name __pycache__ -type d -prune -not -path "./$(VENV)/*" -exec rm -rf {} +
