# Two commands do all the set-up on a fresh Debian/Ubuntu machine:
#   make demo   - the demo: a window where there is a display, else sciscope-demo.png
#   make test   - the whole test suite (renders on lavapipe when there is no GPU)
VENV ?= .venv
PYTHON ?= python3
PY := $(VENV)/bin/python
STAMP := $(VENV)/.sciscope-installed

.PHONY: setup demo test bench lint vulkan clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[all]"
	$(PY) -m compileall -q src >/dev/null
	touch $(STAMP)

vulkan:
	@sh tools/ensure_vulkan.sh

setup: vulkan $(STAMP)

demo: setup
	$(PY) -m sciscope demo

test: setup
	$(PY) -m ruff check src tests benchmarks tools
	$(PY) -m pytest -q

bench: setup
	$(PY) benchmarks/run.py

clean:
	rm -rf $(VENV) build *.egg-info
