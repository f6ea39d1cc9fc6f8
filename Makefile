# tetrapore: `make demo` and `make test` do everything on a fresh Debian machine.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
SOURCES := $(shell find cpp bindings -name '*.cpp' -o -name '*.h') CMakeLists.txt pyproject.toml

.PHONY: all demo test lint bench clean system FORCE

all: $(VENV)/.built

system:
	PYTHON=$(PYTHON) tools/install-system-deps.sh

$(VENV)/.deps: pyproject.toml tools/install-system-deps.sh
	PYTHON=$(PYTHON) tools/install-system-deps.sh
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q "scikit-build-core>=0.10" "nanobind>=2.4" cmake ninja
	$(PY) -m pip install -q "numpy>=1.24" "pytest>=8" "ruff>=0.6" "scipy>=1.10" "matplotlib>=3.7" \
	    "meshio>=5.3" "dask[distributed]>=2024.1" "tqdm>=4.60" "pandas>=2.0" "pyamg>=5.0" "threadpoolctl>=3.1" "openpnm>=3.4"
	touch $@

# The editable install maps the package's Python files by name: a file added,
# renamed or removed needs a reinstall, so their list is a prerequisite.
$(VENV)/.pyfiles: FORCE | $(VENV)/.deps
	@find src -name '*.py' | sort > $@.new
	@cmp -s $@.new $@ && rm $@.new || mv $@.new $@

# Incremental: the build directory (build/) is kept, so only changed C++ recompiles.
$(VENV)/.built: $(VENV)/.deps $(VENV)/.pyfiles $(SOURCES)
	$(PY) -m pip install -q --no-build-isolation --no-deps -e . \
	    -Ccmake.define.CMAKE_BUILD_PARALLEL_LEVEL=2
	touch $@

demo: $(VENV)/.built
	$(VENV)/bin/tetrapore demo

test: $(VENV)/.built
	$(VENV)/bin/ruff check src tests benchmarks
	$(PY) -m pytest -q

bench: $(VENV)/.built
	$(PY) benchmarks/bench_network.py

clean:
	rm -rf build $(VENV) src/tetrapore/*.so
