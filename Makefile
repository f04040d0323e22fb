# formation-sitl: `make test` and `make demo` are the two commands the README promises.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install test demo clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev,clients]'
	# MAVProxy headless: its full install pulls ~1 GB of GUI libraries it does not need here.
	$(BIN)/pip install -q --no-deps mavproxy
	$(BIN)/pip install -q pyserial defusedxml pynmeagps lxml fastcrc pillow
	touch $(STAMP)

install: $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q

demo: $(STAMP)
	$(BIN)/formation run config/missions/paper_wedge.yaml

clean:
	rm -rf $(VENV) runs .pytest_cache
