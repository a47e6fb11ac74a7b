# elastoslide: the README's commands. Each target does its own setup on a fresh
# machine: Debian packages (when missing), a virtual environment in .venv, the package.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
BUILD := build/python
DEBS := libeigen3-dev libsuitesparse-dev libopenblas-dev libgtest-dev
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: setup install test demo bench clean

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

test: install
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 $(VENV)/bin/ctest --test-dir $(BUILD) --output-on-failure -j2
	$(PY) -m pytest -q

demo: install
	$(VENV)/bin/elastoslide reproduce --out out

bench: install
	$(BUILD)/elastoslide_bench --out bench/results.json

clean:
	rm -rf build $(VENV) out
