# Two commands do all the set-up on a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
VENDOR := static/vendor

.PHONY: setup demo serve test bench clean

setup: .stamp-python $(VENDOR)/htmx.min.js

.stamp-python: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $@

# htmx comes from the npm registry, pinned by package-lock.json, copied into a git-ignored folder.
$(VENDOR)/htmx.min.js: package.json package-lock.json
	npm ci --no-audit --no-fund --loglevel=error
	mkdir -p $(VENDOR)
	cp node_modules/htmx.org/dist/htmx.min.js node_modules/htmx-ext-sse/dist/sse.js $(VENDOR)/
	touch $@

demo: setup
	$(BIN)/touchline demo
	$(BIN)/touchline serve

serve: setup
	$(BIN)/touchline serve

test: setup
	$(BIN)/pytest

bench: setup
	$(BIN)/python bench/ingest.py
	$(BIN)/python bench/monitor.py
	$(BIN)/python bench/pitch.py
	$(BIN)/python bench/recognition.py
	$(BIN)/python bench/gamecontroller.py

clean:
	rm -rf $(VENV) node_modules $(VENDOR) .stamp-python
