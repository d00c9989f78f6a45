# polylub: every target bootstraps what it needs into .venv on a fresh machine.
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip
CMAKE := $(VENV)/bin/cmake
CTEST := $(VENV)/bin/ctest
# liblammps (PyPI wheel) needs the mpich wheel's libmpi from $(VENV)/lib.
export LD_LIBRARY_PATH := $(abspath $(VENV))/lib$(if $(LD_LIBRARY_PATH),:$(LD_LIBRARY_PATH))

SOURCES := $(shell find include src python -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.py' \)) \
           CMakeLists.txt pyproject.toml

.PHONY: run demo validate test bench pytest ctest build sysdeps clean lammps

# The main job: a 500-sphere frictional shear run (examples/bidisperse_shear.toml)
# into runs/bidisperse_shear (replaced on every `make run`).
run: build
	rm -rf runs/bidisperse_shear
	$(VENV)/bin/polylub run examples/bidisperse_shear.toml --out runs/bidisperse_shear

# The suspension validation of docs/validation.md (hours; resumable; not in CI).
validate: build
	$(PY) validation/run_validation.py all --jobs $(or $(JOBS),2)
	$(PY) validation/lfdem_runs.py run --jobs $(or $(JOBS),2)
	$(PY) validation/lfdem_runs.py collect

# The note's section IV table (the pair physics at a glance).
demo: build
	$(PY) -m polylub.demo

test: build lammps ctest pytest

bench: build
	$(PY) benchmarks/bench_pair.py

pytest: build
	$(PY) -m pytest -q tests

ctest: $(VENV)/.deps
	$(CMAKE) -S tests/cpp -B build/cpp -DCMAKE_BUILD_TYPE=Release -G Ninja -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja >/dev/null
	$(CMAKE) --build build/cpp
	$(CTEST) --test-dir build/cpp --output-on-failure

build: $(VENV)/.built

# LAMMPS plugin (pair_style polylub, polylub/omp) against the PyPI lammps wheel.
lammps: $(VENV)/.deps
	$(CMAKE) -S lammps -B lammps/build -DCMAKE_BUILD_TYPE=Release -G Ninja -DCMAKE_MAKE_PROGRAM=$(abspath $(VENV))/bin/ninja -DPython3_EXECUTABLE=$(abspath $(PY)) >/dev/null
	$(CMAKE) --build lammps/build

$(VENV)/.built: $(VENV)/.deps $(SOURCES)
	$(PIP) install -q --no-build-isolation --no-deps .
	touch $@

# Debian packages: a C++ compiler, python venv support and GoogleTest.
sysdeps:
	@if ! command -v g++ >/dev/null || [ ! -f /usr/include/gtest/gtest.h ] || ! python3 -c 'import venv, ensurepip' 2>/dev/null; then \
	  echo "installing Debian packages: g++ libgtest-dev python3-venv python3-dev"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq g++ libgtest-dev python3-venv python3-dev >/dev/null; \
	fi

$(VENV)/.deps: requirements-dev.txt | sysdeps
	@[ -x $(PY) ] || python3 -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q -r requirements-dev.txt
	touch $@

clean:
	rm -rf build $(VENV)/.built
