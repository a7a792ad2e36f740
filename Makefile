# neuroarm: the everyday commands. `make help` lists them.
PYTHON ?= python

.PHONY: help setup test test-fast lint format smoke smoke-sweep summary

help:
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/'

setup: ## install neuroarm and its dev tools into the current Python
	$(PYTHON) -m pip install -e ".[dev]"

test: ## run the whole test suite (what CI runs)
	$(PYTHON) -m pytest

test-fast: ## the tests without the closed-loop learning run
	$(PYTHON) -m pytest -m "not learning"

lint: ## check formatting and lint rules
	ruff format --check . && ruff check .

format: ## format and fix what ruff can
	ruff format . && ruff check --fix .

smoke: ## the full pipeline at tiny scale, seconds
	$(PYTHON) reproduce/run.py +experiment=smoke

smoke-sweep: ## a two-point sweep at tiny scale
	$(PYTHON) reproduce/run.py -m +experiment=smoke n_neurons=100,200

summary: ## per-run, per-phase summary of every stored run
	$(PYTHON) analysis/summarize.py
