# elastoslide: the README's commands. Each target does its own setup on a fresh
# machine: Debian packages (when missing), a virtual environment in .venv, the package.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
BUILD := build/python
DEBS := libeigen3-dev libsuitesparse-dev libopenblas-dev libgtest-dev
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

# `pip install .` builds the core and the module only; the GoogleTest suite and the bench
# are built by the targets that run them, in the same build folder.
DEV_BUILD := --config-settings=cmake.define.ELASTOSLIDE_TESTS=ON --config-settings=cmake.define.ELASTOSLIDE_BENCH=ON
DIST := build/dist

.PHONY: setup install develop test test-wheel wheel sanitize demo bench docs clean

setup: $(VENV)/.setup-done

$(VENV)/.setup-done: pyproject.toml Makefile
	@missing=""; for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; fi
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q scikit-build-core pybind11 cmake ninja
	touch $@

install: setup
	$(PY) -m pip install -q --no-build-isolation ".[test]"

# The package with the GoogleTest suite and the bench built beside it (build/python).
develop: setup
	$(PY) -m pip install -q --no-build-isolation $(DEV_BUILD) ".[test]"

# Both suites record the validation page's numbers as they assert them: ctest appends the C++
# rows to build/validation/cpp.jsonl, pytest merges them with its own into
# build/validation/report.json (tests/python/validation_report.py), which `make docs` renders.
VALIDATION := build/validation
test: develop
	rm -f $(VALIDATION)/cpp.jsonl && mkdir -p $(VALIDATION)
	ELASTOSLIDE_VALIDATION_DIR=$(CURDIR)/$(VALIDATION) OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 \
	  $(VENV)/bin/ctest --test-dir $(BUILD) --output-on-failure -j2
	$(PY) -m pytest -q

# The validation report comes from the test suite; without one, `make docs` runs `make test` first.
$(VALIDATION)/report.json:
	$(MAKE) test

# The Sphinx site in build/docs/html, warnings as errors: the pages, the gallery (its scripts run
# here), the API reference, the tables generated from the validation report and bench/results.json.
DOCS_EXTRA = $(PY) -c "import tomllib; print(' '.join(tomllib.load(open('pyproject.toml', 'rb'))['project']['optional-dependencies']['docs']))"
$(VENV)/.docs-done: pyproject.toml | setup
	$(DOCS_EXTRA) | xargs $(PY) -m pip install -q
	touch $@

docs: install $(VENV)/.docs-done $(VALIDATION)/report.json
	$(PY) -m sphinx -W --keep-going -b html -d build/docs/doctrees docs build/docs/html

# The C++ core and its GoogleTest suite under AddressSanitizer + UndefinedBehaviorSanitizer,
# in its own build folder: -O1 with Eigen's assertions on (no NDEBUG), any report fatal.
# Left out: the control gradient checks on the 40×2×2 beam (20-odd runs each, 10-20 min
# apiece under the sanitizers); ControlSensitivity.* runs the same code on a small problem.
SANITIZE_EXCLUDE := ^ControlGradient\.|^ControlObjective\.
SANITIZE_BUILD := build/sanitize
SANITIZE_FLAGS := -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
sanitize: setup
	$(VENV)/bin/cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_MAKE_PROGRAM=$(CURDIR)/$(VENV)/bin/ninja \
	  -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
	  -DELASTOSLIDE_PYTHON=OFF -DELASTOSLIDE_TESTS=ON
	$(VENV)/bin/cmake --build $(SANITIZE_BUILD)
	ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1 \
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 $(VENV)/bin/ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j2 \
	  -E '$(SANITIZE_EXCLUDE)'

demo: install
	$(VENV)/bin/elastoslide reproduce --out out

bench: develop
	$(BUILD)/elastoslide_bench --out bench/results.json

# A wheel that carries its libraries: built in its own folder (build/wheel) without the
# test suite, as a user's `pip install .` would be (GoogleTest hidden from CMake: the
# build must not need it), then repaired by auditwheel, which copies SuiteSparse,
# OpenBLAS/LAPACK and libgomp into elastoslide.libs/ and tags it manylinux for this glibc;
# plus the sdist. Both land in build/dist.
wheel: setup
	$(PY) -m pip install -q auditwheel patchelf build
	rm -rf $(DIST)
	$(PY) -m pip wheel -q --no-build-isolation --no-deps -w $(DIST)/raw \
	  --config-settings=build-dir=build/wheel \
	  --config-settings=cmake.define.CMAKE_DISABLE_FIND_PACKAGE_GTest=ON .
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(VENV)/bin/auditwheel repair -w $(DIST) $(DIST)/raw/elastoslide-*.whl
	$(PY) -m build --sdist --no-isolation --outdir $(DIST) .

# The repaired wheel in a fresh virtual environment: tests/packaging (ldd, a run, the smoke tests).
test-wheel: wheel
	$(PY) -m pip install -q pytest
	ELASTOSLIDE_WHEEL_DIR=$(DIST) $(PY) -m pytest -q tests/packaging

clean:
	rm -rf build $(VENV) out docs/_generated docs/gallery docs/sg_execution_times.rst
