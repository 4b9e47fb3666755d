# `make optimize` and `make test` are all the set-up a fresh machine needs:
# each (re)builds .venv/ from pyproject.toml when it is missing or older.
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
BIN := $(VENV)/bin

.PHONY: optimize test benchmark clean-venv schema

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e '.[test]'
	touch $@

optimize: $(STAMP)
	$(BIN)/optdesign run-all problems --results results

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -q

benchmark: $(STAMP)
	for b in benchmarks/*.py; do $(BIN)/python $$b || exit 1; done

# problems/schema.json: what editors validate problem files with (a test keeps it equal to `optdesign schema`)
schema: $(STAMP)
	$(BIN)/optdesign schema > problems/schema.json

clean-venv:
	rm -rf $(VENV)
