# The two commands of the README. Each one does all of its set-up on a fresh machine that has python3.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test demo lint venv bench clean

WEB_STAMP := web/node_modules/.installed

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# three.js and the Khronos glTF validator for the viewer and the glTF tests (web/package-lock.json)
$(WEB_STAMP): web/package.json web/package-lock.json
	@if command -v npm >/dev/null 2>&1; then cd web && npm ci --no-audit --no-fund --loglevel=error && touch node_modules/.installed; \
	else echo "npm not found: install nodejs and npm for the glTF viewer and its tests"; fi

venv: $(STAMP) $(WEB_STAMP)

lint: $(STAMP)
	$(BIN)/ruff check varteng tests benchmarks examples
	$(BIN)/mypy  # varteng/scene and varteng/runtime ([tool.mypy] in pyproject.toml)

test: $(STAMP) $(WEB_STAMP) lint
	$(BIN)/python -m pytest

demo: $(STAMP)
	$(BIN)/varteng demo

bench: $(STAMP)
	$(BIN)/varteng bench

clean:
	rm -rf $(VENV) out build dist
