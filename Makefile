# pschema — developer entry points. `make install` then `make test` on a fresh machine.
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= $(MUJOCO_GL)

# requirements.lock pins every dependency (runtime + dev + ray, transitive ones, build tools) with
# hashes, for CPython 3.11 on Linux: `make install` installs exactly it, `make lock` refreshes it.
# pyproject.toml keeps compatible ranges for people who `pip install` the wheel.
LOCK := requirements.lock
UV_VERSION := 0.13.15
LATEST ?= .venv-latest

.PHONY: install lock test test-fast test-latest lint bench tables clean

install:
	bash scripts/install_system_deps.sh
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --require-hashes --no-deps -r $(LOCK)
	$(BIN)/python -m pip install -q --no-deps --no-build-isolation -e .
	$(BIN)/python scripts/check_lock.py --installed

# Re-resolve the lock from pyproject.toml's ranges (newest versions the registry serves today).
# Then: make install && make test, and `make tables` if results/ changed (see README).
lock:
	$(PY) -m venv .venv-lock
	.venv-lock/bin/python -m pip install -q uv==$(UV_VERSION)
	.venv-lock/bin/uv pip compile pyproject.toml scripts/lock-build.in --extra dev --extra ray --extra models \
	  --python-version 3.11 --python-platform linux --generate-hashes --no-header \
	  --custom-compile-command 'make lock' -o $(LOCK)
	$(PY) scripts/check_lock.py

# The early warning that a release breaks us (not run by CI): the newest versions pyproject.toml
# admits, in a throwaway venv, run test-fast.
test-latest:
	rm -rf $(LATEST)
	$(PY) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install -q --upgrade pip
	$(LATEST)/bin/python -m pip install -q --upgrade -e '.[dev,ray]'
	$(LATEST)/bin/python -m pip list --format freeze | grep -iE '^(mujoco|numpy|opencv|ray|foxglove)'
	PSCHEMA_UNLOCKED=1 $(LATEST)/bin/python -m pytest -q -m "not reproduction"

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
	rm -rf runs .pytest_cache .mypy_cache .ruff_cache .venv-lock $(LATEST)
