# Two commands for users: `make demo` and `make test` (each installs what it needs).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install demo test test-random test-slow bench clean

install: $(STAMP)

# Reinstall only when the pinned stack or the package metadata changes.
$(STAMP): requirements.txt pyproject.toml setup.py setup.cfg
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --disable-pip-version-check -q --upgrade pip
	$(BIN)/pip install --disable-pip-version-check -q -r requirements.txt -c constraints.txt
	$(BIN)/pip install --disable-pip-version-check -q --no-deps --no-build-isolation -e .
	touch $(STAMP)

demo: install
	$(BIN)/t2g-ros-demo

# One pytest worker per core (pytest-xdist), each test file on one worker (module fixtures start once).
TEST_WORKERS ?= 2

test: install
	$(BIN)/python -m pytest -q -p no:cacheprovider -p no:randomly --durations=15 -n $(TEST_WORKERS) --dist loadfile

# The suite in random order (pytest-randomly); it prints its seed, and SEED=N repeats an order.
ifndef SEED
SEED := $(shell python3 -c "import random; print(random.randrange(10**6))")
endif
test-random: install
	@echo "random order, seed $(SEED); repeat with: make test-random SEED=$(SEED)"
	$(BIN)/python -m pytest -q -p no:cacheprovider -p randomly --randomly-seed=$(SEED)

test-slow: install
	$(BIN)/python -m pytest -q -p no:cacheprovider -m slow

bench: install
	$(BIN)/python scripts/bench_hand.py
	$(BIN)/t2g bench --json out/bench.json

clean:
	rm -rf $(VENV) build *.egg-info
