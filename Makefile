# Two entry points that set themselves up on a fresh machine with Python 3.11:
#   make evolve   the main job
#   make test     the whole default test suite
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: evolve test lint bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test,ray,fast,env]'
	touch $(STAMP)

evolve: $(STAMP)
	$(BIN)/neatsoccer evolve phase2 --backend process --resume --export

test: $(STAMP)
	$(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check neatsoccer tests benchmarks

bench: $(STAMP)
	$(BIN)/python benchmarks/world_step.py

clean:
	rm -rf $(VENV) runs .pytest_cache
