# The README's two commands: `make demo` (main job) and `make test`; `make bench` for speed.
# Each creates or reuses .venv and installs everything from this repository's own files.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: venv demo env-demo test test-all test-warp bench lint clean

venv: $(STAMP)

$(STAMP): setup.py constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt torch==2.13.0
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[dev]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m mushroom_loco.demo --out outputs/demo

env-demo: $(STAMP)
	$(BIN)/python -m mushroom_loco.env_demo --out outputs/env_demo

test: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow"

test-all: $(STAMP)
	$(BIN)/python -m pytest -q

# the warp physics backend on Warp's CPU device (installs mujoco-warp + warp-lang, ~420 MB, once;
# the first run compiles Warp's kernels, ~25 s here, cached in ~/.cache/warp)
test-warp: $(STAMP)
	$(BIN)/python -m pip install --quiet -c constraints.txt -e ".[warp]"
	$(BIN)/python -m pytest -q -m warp

bench: $(STAMP)
	$(BIN)/python benchmarks/env_step.py

lint: $(STAMP)
	$(BIN)/ruff check mushroom_loco tests benchmarks

clean:
	rm -rf $(VENV) outputs
