VENV ?= .venv
PYTHON ?= python3
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install demo test lint bench clean check-java

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

check-java:
	@command -v java >/dev/null 2>&1 || { echo "kitcomp: java not found; the ENHSP planner needs Java 17+ (e.g. apt-get install openjdk-17-jre-headless)"; exit 2; }

demo: install
	$(BIN)/kitcomp compile examples/a2b2c1 -o build/a2b2c1
	@echo
	@cat build/a2b2c1/problem.pddl | head -20

test: install
	$(BIN)/python -m pytest

lint: install
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/mypy

bench: install
	$(BIN)/python -m benchmarks.compile

clean:
	rm -rf build .pytest_cache .mypy_cache .ruff_cache
