# orient-cell: `make demo` and `make test` do the whole set-up from a fresh clone.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: venv test lint demo bench faults soak clean

venv: $(STAMP)

# compat editable mode puts the project root on sys.path, so the tests/<pkg> mirror folders
# never shadow the real packages. Reinstall when anything the install lays down changes (metadata, package.xml, ROS wrappers).
$(STAMP): pyproject.toml setup.py $(wildcard */package.xml) $(wildcard scripts/ros/*/*) config/cell.yaml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip==26.3
	$(BIN)/python -m pip install --quiet -e '.[test]' --config-settings editable_mode=compat
	@touch $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy orient_msgs_json orient_planner_pkg orient_sim_pkg

test: lint
	$(BIN)/python -m pytest -q

demo: $(STAMP)
	$(BIN)/python -m orient_planner_pkg.tools.demo

bench: $(STAMP)
	$(BIN)/python bench/planner.py
	$(BIN)/python bench/service.py
	$(BIN)/python bench/cell.py
	$(BIN)/python bench/recorder.py

# long campaigns (not in make test): all 20 node x phase faults; the soak (see bench/soak.py)
faults: $(STAMP)
	nice $(BIN)/python bench/faults.py

soak: $(STAMP)
	nice $(BIN)/python bench/soak.py

clean:
	rm -rf $(VENV) build *.egg-info
