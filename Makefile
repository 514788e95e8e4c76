# Two commands do all the set-up on a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
VENDOR := static/vendor

.PHONY: setup demo serve check test bench clean

setup: .stamp-python $(VENDOR)/.stamp

# The monitor's hot modules are compiled with mypyc (setup.py): built once more without isolation, in the venv that
# has mypy and the libraries their types name; built again whenever one of them changes.
MONITOR := $(wildcard webapp/monitor/*.py)

.stamp-python: pyproject.toml setup.py $(MONITOR)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet -e '.[dev]'
	$(BIN)/pip install --quiet 'setuptools>=70.1'
	$(BIN)/pip install --quiet --no-build-isolation --no-deps -e .
	touch $@

# htmx and Swagger UI come from the npm registry, pinned by package-lock.json, copied into a git-ignored folder.
$(VENDOR)/.stamp: package.json package-lock.json
	npm ci --no-audit --no-fund --loglevel=error
	mkdir -p $(VENDOR)/swagger-ui
	cp node_modules/htmx.org/dist/htmx.min.js node_modules/htmx-ext-sse/dist/sse.js $(VENDOR)/
	cp node_modules/swagger-ui-dist/swagger-ui-bundle.js node_modules/swagger-ui-dist/swagger-ui.css $(VENDOR)/swagger-ui/
	touch $@

demo: setup
	$(BIN)/touchline demo
	$(BIN)/touchline serve

serve: setup
	$(BIN)/touchline serve

# The tools that keep the code in shape (lint, format, types), then the whole suite on SQLite, then again on
# PostgreSQL where a server answers (.ci/postgres starts one): there, the tests that open a store (tests/conftest.py).
CHECKED := webapp tests bench migrations

check: setup
	$(BIN)/ruff check $(CHECKED)
	$(BIN)/ruff format --check $(CHECKED)
	$(BIN)/mypy

test: check
	env -u TOUCHLINE_TEST_POSTGRES $(BIN)/pytest
	@if url=$$($(BIN)/python -m tests.postgres); then \
	  echo "PostgreSQL answers at $${url##*@}: every test that opens a store again, on PostgreSQL"; \
	  TOUCHLINE_TEST_POSTGRES=$$url $(BIN)/pytest; \
	elif [ "$$CI" = "true" ]; then \
	  echo "PostgreSQL does not answer, and under CI the suite must run on it too (.ci/postgres starts it)"; exit 1; \
	else \
	  echo "PostgreSQL does not answer (set TOUCHLINE_TEST_POSTGRES, or run .ci/postgres as root): the suite ran on SQLite only"; \
	fi

bench: setup
	$(BIN)/python bench/ingest.py
	$(BIN)/python bench/monitor.py
	$(BIN)/python bench/pitch.py
	$(BIN)/python bench/viewer.py
	$(BIN)/python bench/recognition.py
	$(BIN)/python bench/gamecontroller.py
	$(BIN)/python bench/pages.py
	$(BIN)/python bench/gc3log.py

clean:
	rm -rf $(VENV) node_modules $(VENDOR) .stamp-python build webapp/monitor/*.so
