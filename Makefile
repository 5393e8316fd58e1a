# cablespan: two commands do all the set-up on a fresh clone.
#   make demo   create/refresh .venv, then run the main job (writes into out/)
#   make test   create/refresh .venv, then lint (ruff, import contracts) and run the whole test suite
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.cablespan-installed
OUT    ?= out

.PHONY: all demo test lint venv clean

all: test

# The venv is (re)built whenever pyproject.toml changes.
$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev,distributed]'
	@touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(PY) scripts/demo.py --out $(OUT)

lint: $(STAMP)
	$(VENV)/bin/ruff check src tests scripts
	$(VENV)/bin/ruff format --check src tests scripts
	$(VENV)/bin/lint-imports

# Two test processes (CI has 2 cores): the suite is numba- and process-heavy, and halves in wall
# time. Each process compiles what the on-disk JIT cache lacks; numba writes its cache
# atomically (temporary file, then rename), so the two never read a half-written entry.
test: lint
	$(PY) -m pytest -n 2

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .ruff_cache .hypothesis
