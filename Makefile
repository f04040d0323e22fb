# formation-sitl: `make test` and `make demo` are the two commands the README promises.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install test test-fast demo clean

# MAVProxy headless (for the client tests): its full install pulls ~1 GB of GUI libraries it
# does not need here, so install what its console mode uses, then it without deps. (A comment
# stands outside the recipe: inside, make would echo it as a command.)
$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev,clients]'
	$(BIN)/pip install -q pyserial defusedxml pynmeagps lxml fastcrc pillow
	$(BIN)/pip install -q --no-deps mavproxy
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q

# the inner loop: everything but the long flights and the third-party clients (CI runs `test`)
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow and not clients"

demo: $(STAMP)
	$(BIN)/formation run config/missions/paper_wedge.yaml

clean:
	rm -rf $(VENV) runs .pytest_cache
