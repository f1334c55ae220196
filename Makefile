# pschema — developer entry points. `make install` then `make test` on a fresh machine.
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= $(MUJOCO_GL)

.PHONY: install test test-fast lint bench tables clean

install:
	bash scripts/install_system_deps.sh
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev,ray]'

test:
	$(BIN)/python -m pytest -q

test-fast:
	$(BIN)/python -m pytest -q -m "not reproduction"

lint:
	$(BIN)/ruff check pschema tests bench
	$(BIN)/mypy

bench:
	@for b in bench/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

tables:
	$(BIN)/python -m pschema.report.tables

clean:
	rm -rf runs .pytest_cache .mypy_cache .ruff_cache
