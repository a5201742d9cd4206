VENV ?= .venv
PYTHON ?= python3
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install demo test test-fast fuzz lint bench clean check-java

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,plot,mesh,sim]'
	# bytecode, as installing a wheel writes it: start-up stays fast where PYTHONDONTWRITEBYTECODE is set
	$(BIN)/python -m compileall -q src
	touch $(STAMP)

install: $(STAMP)

JAVA_HINT := the ENHSP planner needs Java 17 or newer on the PATH (e.g. apt-get install openjdk-17-jre-headless)

# The major version of `java -version`: "17.0.9" -> 17, "1.8.0_392" -> 8, "21-ea" -> 21.
check-java:
	@command -v java >/dev/null 2>&1 || { echo "kitcomp: java not found: $(JAVA_HINT)"; exit 2; }
	@major=$$(java -version 2>&1 | awk -F'"' '/version "/ { n = split($$2, v, "."); \
		m = (v[1] == "1" && n > 1) ? v[2] : v[1]; sub(/[^0-9].*/, "", m); print m; exit }'); \
	if [ -z "$$major" ]; then echo "kitcomp: cannot tell the version of $$(command -v java): $(JAVA_HINT)"; exit 2; fi; \
	if [ "$$major" -lt 17 ]; then echo "kitcomp: $$(command -v java) is Java $$major: $(JAVA_HINT)"; exit 2; fi

PUT_B := put-part robot_1 part_b_1 kit_a2b2c1 work_table_1 part_b_tray

demo: install check-java
	$(BIN)/kitcomp compile examples/a2b2c1 -o build/a2b2c1
	$(BIN)/kitcomp plan examples/a2b2c1 -o build/a2b2c1
	$(BIN)/kitcomp check-predicates examples/a2b2c1/scenes/06-after-put-part-b.json \
		--action "$(PUT_B)" --phase post
	$(BIN)/kitcomp check-predicates examples/a2b2c1/scenes/90-failed-part-dropped.json \
		--action "$(PUT_B)" --phase post --explain --plot build/a2b2c1/failed.png; \
		test $$? -eq 1  # the failed step is reported as such
	$(BIN)/kitcomp commands build/a2b2c1/plan.txt --cell examples/a2b2c1 \
		-o build/a2b2c1/program.xml > build/a2b2c1/commands.txt
	tail -1 build/a2b2c1/commands.txt

# check-java first: without Java 17 the planning tests would skip and the run look green.
# The tests run on every core (pytest-xdist), the ones marked slow first (tests/conftest.py),
# in that order (--no-loadscope-reorder), a core given more when it has two or fewer left, so
# that no core is left with a queue of long ones at the end; the tests of a module that marks
# itself xdist_group (costly module fixtures) go to one core, which makes each fixture once;
# test-fast leaves out those marked slow. Bytecode is written even where the environment says
# not to (PYTHONDONTWRITEBYTECODE), so that a second run does not rewrite every test module's
# asserts again (about 3 s on each core).
test: install check-java
	PYTHONDONTWRITEBYTECODE= $(BIN)/python -m pytest -n auto --dist loadgroup --no-loadscope-reorder

test-fast: install check-java
	PYTHONDONTWRITEBYTECODE= $(BIN)/python -m pytest -n auto --dist loadgroup --no-loadscope-reorder -m "not slow"

# The property test of damaged input with FUZZ_EXAMPLES random examples per file (the suite
# draws a few fixed ones).
FUZZ_EXAMPLES ?= 300
fuzz: install
	KITCOMP_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(BIN)/python -m pytest -n auto tests/test_fuzz.py

lint: install
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/mypy

bench: install check-java
	$(BIN)/python -m benchmarks.compile
	$(BIN)/python -m benchmarks.relations
	$(BIN)/python -m benchmarks.perception
	$(BIN)/python -m benchmarks.plan
	$(BIN)/python -m benchmarks.counting
	$(BIN)/python -m benchmarks.startup
	$(BIN)/python -m benchmarks.scale
	$(BIN)/python -m benchmarks.cell
	$(BIN)/python -m benchmarks.reasons
	$(BIN)/python -m benchmarks.twin
	$(BIN)/python -m benchmarks.readme

clean:
	rm -rf build .pytest_cache .mypy_cache .ruff_cache
