# `make optimize`, `make test` and `make quick` are all the set-up a fresh
# machine needs: each (re)builds .venv/ from requirements.lock (the pinned
# versions the committed results were made with) when it is missing or older.
# `make lock` refreshes the lock from pyproject.toml's ranges.
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
BIN := $(VENV)/bin

.PHONY: optimize test quick benchmark clean-venv schema mutants lock

PIP := $(BIN)/python -m pip install --quiet --disable-pip-version-check

$(STAMP): requirements.lock pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(PIP) -r requirements.lock
	$(PIP) --no-deps -e .
	touch $@

# requirements.lock: the runtime and test dependencies, pinned (pip-tools).
# Pins already in the lock are kept; `make lock UPGRADE=--upgrade` moves each
# to the newest version pyproject.toml's ranges allow (then regenerate results/).
UPGRADE ?=
lock:
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(PIP) 'pip-tools>=7.4,<8'
	$(BIN)/pip-compile --quiet --strip-extras --no-emit-index-url --no-emit-find-links --extra test \
		$(UPGRADE) --output-file requirements.lock pyproject.toml

# One worker per core: run-all starts the longest problem first (pipeline/runall.py
# longest_first), so it has a core of its own while the others share the rest. With
# twice the cores, ye2023-flight shared a core for its first minute and then ran alone.
JOBS ?= $(shell $(BIN)/python -c "import glob, os; print(max(1, min(len(glob.glob('problems/*.yaml')), os.cpu_count() or 1)))")

optimize: $(STAMP)
	$(BIN)/optdesign run-all problems --results results -j $(JOBS)

# What CI runs: lint, then the whole suite on two workers (pytest-xdist).
test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q -n 2 --dist loadgroup

# Feedback in a minute: all but the tests marked slow (real processes, PDFs,
# full pipeline runs; docs/validation.md says where their claims are checked).
quick: $(STAMP)
	$(BIN)/python -m pytest -q -n 2 --dist loadgroup -m "not slow"

benchmark: $(STAMP)
	for b in benchmarks/*.py; do $(BIN)/python $$b || exit 1; done

# problems/schema.json: what editors validate problem files with (a test keeps it equal to `optdesign schema`)
schema: $(STAMP)
	$(BIN)/optdesign schema > problems/schema.json

# Mutation testing of geometry/, model/ and design/constraints.py with the
# quick tier's tests of them ([tool.mutmut] in pyproject.toml: -m "not slow");
# slow, so not part of CI.
# Survivors: `$(BIN)/mutmut results`, one diff: `$(BIN)/mutmut show NAME`.
# MUTANTS: mutant names or globs (e.g. 'optdesign.codesign.run.*'), run on top of the kept
# mutants/; empty: every mutant from scratch (hours on two cores). Scores: tests/mutmut_scores.py.
MUTANTS ?=
mutants: $(STAMP)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test,mutation]'
	$(if $(MUTANTS),,rm -rf mutants)
	$(BIN)/mutmut run --max-children 2 $(MUTANTS)
	$(BIN)/mutmut export-cicd-stats && cat mutants/mutmut-cicd-stats.json
	$(BIN)/python tests/mutmut_scores.py

clean-venv:
	rm -rf $(VENV)
