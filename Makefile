# boxpush2d: `make demo` runs the main job, `make test` runs lint, format check and tests.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: setup test lint demo clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[dev]'
	touch $(STAMP)

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

# One pytest worker per core of the 2-core machines CI runs on (`make test WORKERS=4` elsewhere); loadgroup
# keeps the tests of a shared module fixture in one worker (tests/conftest.py marks them).
WORKERS ?= 2
test: lint
	$(BIN)/python -m pytest -n $(WORKERS) --dist loadgroup

demo: setup
	$(BIN)/boxpush2d demo --out out --study experiments/demo/study.yaml

clean:
	rm -rf out .pytest_cache .ruff_cache .hypothesis
