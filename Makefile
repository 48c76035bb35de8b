# orient-cell: `make demo` and `make test` do the whole set-up from a fresh clone.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: venv test lint demo bench bench-planner-all faults soak clean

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

# One run writes every benchmark's figures to bench/results/ and the README's table of figures,
# targets and the machine to bench/results/summary.md. QUICK=1: short runs of every benchmark.
BENCH_RESULTS := bench/results
QUICK_FLAG := $(if $(QUICK),--quick,)
CELL_TRIALS := $(if $(QUICK),--trials 10,)

bench: $(STAMP)
	@mkdir -p $(BENCH_RESULTS)
	$(BIN)/python bench/planner.py $(QUICK_FLAG) --sections speed --json $(BENCH_RESULTS)/planner_speed.json > $(BENCH_RESULTS)/planner_speed.md && cat $(BENCH_RESULTS)/planner_speed.md
	$(BIN)/python bench/service.py $(QUICK_FLAG) --json $(BENCH_RESULTS)/service.json > $(BENCH_RESULTS)/service.md && cat $(BENCH_RESULTS)/service.md
	$(BIN)/python bench/recorder.py $(QUICK_FLAG) --json $(BENCH_RESULTS)/recorder.json > $(BENCH_RESULTS)/recorder.md && cat $(BENCH_RESULTS)/recorder.md
	$(BIN)/python bench/cell.py $(CELL_TRIALS)
	$(BIN)/python bench/validate.py $(QUICK_FLAG)
	$(BIN)/python bench/summary.py $(BENCH_RESULTS) > $(BENCH_RESULTS)/summary.md && cat $(BENCH_RESULTS)/summary.md

# The planner's other sections (margins, widest-margin search, tolerance classes, sampled members).
bench-planner-all: $(STAMP)
	$(BIN)/python bench/planner.py

# long campaigns (not in make test): all 20 node x phase faults; the soak (see bench/soak.py)
faults: $(STAMP)
	nice $(BIN)/python bench/faults.py

soak: $(STAMP)
	nice $(BIN)/python bench/soak.py

clean:
	rm -rf $(VENV) build *.egg-info
