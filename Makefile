# The two commands of README.md: `make demo` (the paper's example end to end) and
# `make test` (the whole suite, docs included). Both set themselves up; running them again
# does not redo finished work.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
DEB_PACKAGES := libcdd-dev libgmp-dev build-essential python3-dev python3-venv spin lbt
STAMP := $(VENV)/.ltlcomm-installed
JOBS ?= 2
# One BLAS thread per process: the test workers and the build's workers already use both
# cores, and threaded BLAS stalled small matrix products for seconds on a loaded machine.
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1

.PHONY: all setup system-packages demo test lint typecheck pytest docs bench clean

all: test

# Debian packages: install only the missing ones (as root, or through sudo when present).
system-packages:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

# pycddlib is built from its sdist against Debian's libcdd and libgmp, which gives cdd.gmp.
$(STAMP): pyproject.toml | system-packages
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q --no-binary pycddlib -e ".[dev,spot]"
	touch $(STAMP)

setup: system-packages $(STAMP)

# The paper's Section 6 end to end (about 20 s on 2 cores): T, plan, 20 closed-loop runs,
# the figures and a report under out/paper/ (--force: a re-run replaces the previous outputs).
demo: setup
	$(BIN)/ltlcomm run examples/paper.toml --out out/paper --jobs $(JOBS) --force
	@echo "figures: $$(ls out/paper/*.png | tr '\n' ' ')"
	@echo "report:  out/paper/report.md"

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

typecheck: setup
	$(BIN)/mypy

# --dist loadfile: the code blocks of one tutorial page share a namespace and must run in one
# worker, in order.
pytest: setup
	$(BIN)/python -m pytest -n $(JOBS) --dist loadfile

docs: setup
	$(BIN)/python -m sphinx -W --keep-going -q -b html docs docs/_build/html

test: lint typecheck pytest docs

bench: setup
	for b in bench/*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf docs/_build build dist *.egg-info out
