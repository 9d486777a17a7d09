# Onika: the two commands a new user runs (see README.md):
#
#   make run    set up what is missing, then run the main job
#   make test   set up what is missing, then run every test
#
# Set-up installs missing Debian packages with apt-get (as root, or through
# sudo) and the Python packages of pyproject.toml into .venv/.

PYTHON       ?= python3
VENV         := .venv
ONIKA        := $(VENV)/bin/onika
DEB_PACKAGES := gcc g++ make ninja-build pkg-config valgrind libmujoco-dev libsimbody-dev liburdfdom-dev libeigen3-dev libjansson-dev libegl-dev libegl-mesa0 libgl1-mesa-dri zlib1g-dev ffmpeg graphviz fonts-dejavu-core chromium chromium-driver
APP          := examples/apps/tour.app.yaml
SUDO         := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all run test test-python test-runtime fuzz bench quality setup deps venv editor clean

all: run

## run: check the documents, then build the example application and run it against MuJoCo
##      (from build/, where the program writes its logs)
run: setup
	$(ONIKA) check examples modules
	mkdir -p build
	cd build && ../$(ONIKA) run ../$(APP) -o $(notdir $(basename $(basename $(APP)))) -- --report q,q_err --stats

## test: the runtime's C unit tests (also under ASan+UBSan and TSan), then the Python test suite
test: setup test-runtime test-python

test-runtime: deps
	$(MAKE) -C runtime test asan-test tsan-test

test-python: setup
	$(VENV)/bin/python -m pytest -q tests

## bench: the benchmarks of the executive and the compiler, figures against goals
##        (see tests/bench/README.md; the suite runs a quick mode)
bench: setup
	$(MAKE) -C runtime
	$(VENV)/bin/python tests/bench/bench.py

## quality: the example jobs (the tour, reach, reach_pose) on arm3, arm6 and the Panda, one table of figures against
##          their bounds from the run logs (tests/quality/quality.py; the suite asserts the bounds)
quality: setup
	$(VENV)/bin/python tests/quality/quality.py

## fuzz: a long pass of the document fuzzer (the suite runs a quick one)
fuzz: setup
	ONIKA_FUZZ_EXAMPLES=20000 $(VENV)/bin/python -m pytest -q tests/fuzz

setup: deps venv editor

# Debian packages: install the missing ones (apt-get needs root or sudo).
deps:
	@missing=""; \
	for p in $(DEB_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	$(PYTHON) -c 'import venv, ensurepip' 2>/dev/null || missing="$$missing python3-venv"; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q $$missing; \
	fi

venv: $(VENV)/.installed

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -e '.[test]'
	touch $@

# yaml-language-server for tests/editor, from its package-lock.json (npm ci:
# the locked versions, nothing resolved anew); npm from Debian if missing.
EDITOR_LS := tests/editor/node_modules/.package-lock.json
editor: $(EDITOR_LS)

$(EDITOR_LS): tests/editor/package.json tests/editor/package-lock.json
	@command -v npm >/dev/null 2>&1 || { echo "installing Debian packages: nodejs npm"; \
	  $(SUDO) apt-get update -q && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -q nodejs npm; }
	cd tests/editor && npm ci --no-audit --no-fund --loglevel=error
	touch $@

clean:
	$(MAKE) -C runtime clean
	rm -rf build $(VENV) .pytest_cache .hypothesis tests/editor/node_modules
