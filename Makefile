# The two commands of the README. Each one does all of its set-up on a fresh machine that has python3:
# tools/setup.sh installs the Debian packages it needs (as root; otherwise it prints the command),
# then .venv gets varteng with its [dev] extra.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test demo lint venv bench clean fuzz soak setup-test setup-demo

setup-test:
	@PY=$(PY) sh tools/setup.sh test

setup-demo:
	@PY=$(PY) sh tools/setup.sh demo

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
	$(BIN)/ruff check varteng tests benchmarks examples tools
	$(BIN)/mypy  # varteng/scene and varteng/runtime ([tool.mypy] in pyproject.toml)

test: setup-test $(STAMP) $(WEB_STAMP) lint
	$(BIN)/python -m pytest

demo: setup-demo $(STAMP)
	$(BIN)/varteng demo

# 5,000 mutated real files, each in a worker with a 5 s timeout and its memory measured (README)
fuzz: $(STAMP)
	$(BIN)/python tools/fuzz.py --cases 5000 --workers 2 --json out/fuzz.json

# one hour of simulated use: hot reloads, edits, crowds, seeks (tools/soak.py)
soak: $(STAMP)
	$(BIN)/python tools/soak.py --seconds 3600

bench: $(STAMP)
	$(BIN)/varteng bench

clean:
	rm -rf $(VENV) out build dist
