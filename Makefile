# Two commands: `make run` and `make test`. Everything else is set up by them.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
CHROMIUM := /usr/bin/chromium
BROWSER := $(VENV)/.browser

.PHONY: run test lint typecheck unit bench bench-unbounded clean

# The browser test of `assemblyplan show` drives Debian's chromium: installed here when it is
# missing and we are root with apt-get; otherwise the test is skipped (the set-up goes on).
$(BROWSER):
	@if [ -x $(CHROMIUM) ]; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "installing chromium (Debian) for the browser test"; \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) \
	    || echo "chromium could not be installed: the browser test will be skipped"; \
	else echo "no $(CHROMIUM), and no apt-get as root to install it: the browser test will be skipped"; \
	fi
	mkdir -p $(VENV)
	touch $@

$(STAMP): pyproject.toml setup.py src/assemblyplan/planners/movekernel.c $(BROWSER)
	@# the group-move search is C, built by pip: a compiler is installed when there is none
	@if command -v cc >/dev/null 2>&1; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  echo "installing gcc (Debian) to build the compiled search"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gcc libc6-dev; \
	else echo "no C compiler (cc): install one to build the package" >&2; exit 1; \
	fi
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	# bytecode of the sources, which an editable install does not write: without it every
	# command compiles the package first (0.5 s more; PYTHONDONTWRITEBYTECODE keeps it so)
	$(PY) -m compileall -q -j 0 src/assemblyplan > /dev/null
	touch $(STAMP)

EXAMPLE := examples/fig8-four-hands.json

run: $(STAMP)
	mkdir -p build
	$(VENV)/bin/assemblyplan plan $(EXAMPLE) --method mhanded --min-hands -o build/fig8-plan.json --force
	$(VENV)/bin/assemblyplan animate $(EXAMPLE) build/fig8-plan.json -o build/fig8.gif --force
	$(VENV)/bin/assemblyplan animate $(EXAMPLE) build/fig8-plan.json -o build/fig8.png --force
	$(VENV)/bin/assemblyplan plan examples/maze-three-turns.json -o build/maze-plan.json --force
	$(VENV)/bin/assemblyplan animate examples/maze-three-turns.json build/maze-plan.json -o build/maze.gif --force
	$(VENV)/bin/assemblyplan plan examples/shell-window.json -o build/shell-plan.json --force
	$(VENV)/bin/assemblyplan animate examples/shell-window.json build/shell-plan.json -o build/shell.png --force
	$(VENV)/bin/assemblyplan plan examples/burr/cage-4p-8m.xmpuzzle --export build/cage-4p-8m-ours.xmpuzzle --force
	$(VENV)/bin/assemblyplan plan examples/paper/fig4-cube.json -o build/cube-plan.json --force
	$(VENV)/bin/assemblyplan show examples/paper/fig4-cube.json build/cube-plan.json -o build/cube.html --force

bench-unbounded: $(STAMP)
	OPENBLAS_NUM_THREADS=1 $(VENV)/bin/assemblyplan bench unbounded --quick

test: lint typecheck unit

lint: $(STAMP)
	$(VENV)/bin/ruff check src tests
	$(VENV)/bin/ruff format --check src tests

typecheck: $(STAMP)
	$(VENV)/bin/mypy

unit: $(STAMP)
	OPENBLAS_NUM_THREADS=1 $(PY) -m pytest -q

bench: $(STAMP)
	OPENBLAS_NUM_THREADS=1 $(VENV)/bin/assemblyplan bench unbounded --planning
	$(VENV)/bin/assemblyplan bench mhanded examples
	$(VENV)/bin/assemblyplan bench translational examples examples/voxel --runs auto
	$(VENV)/bin/assemblyplan bench burr examples/burr
	$(VENV)/bin/assemblyplan bench paper --tables 3,4 --orders breadth,depth --time-limit 60

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache .mypy_cache .ruff_cache
