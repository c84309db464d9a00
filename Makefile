# The two commands of the README. Each one does all of its set-up on a fresh machine that has python3.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test demo lint venv bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check varteng tests benchmarks examples
	$(BIN)/mypy  # varteng/scene and varteng/runtime ([tool.mypy] in pyproject.toml)

test: $(STAMP) lint
	$(BIN)/python -m pytest

demo: $(STAMP)
	$(BIN)/varteng demo

bench: $(STAMP)
	$(BIN)/varteng bench

clean:
	rm -rf $(VENV) out build dist
