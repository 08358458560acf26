# region_tracking: the two commands of the README, plus benchmarks.
#   make sim    run the simulated team (3 robots, 12 targets) and print the Observation
#   make test   run the whole test suite (what CI runs): lint + mypy, then the rest in
#               parallel (scripts/test.sh; TEST_WORKERS=4, TEST_ARGS=... for pytest)
#   make test-fast  the tests that start no ROS processes (pytest -m "not ros"): a quick loop
#   make bench  run every benchmark under benchmarks/, results in benchmarks/results/ (suite.json, suite.md)
#   make soak   the team over DDS with peer churn, 180 sim s (SOAK_ARGS=--long: 30 sim min)
PY := .venv/bin/python
SIM_ARGS ?=
TEST_ARGS ?=
SOAK_ARGS ?=

.PHONY: venv sim test test-fast bench soak lint clean

venv:
	@bash scripts/setup_venv.sh

sim: venv
	$(PY) -m region_tracking.tools.sim_team $(SIM_ARGS)

test: venv
	TEST_ARGS="$(TEST_ARGS)" bash scripts/test.sh

test-fast: venv
	$(PY) -m pytest -m "not ros" $(TEST_ARGS)

bench: venv
	$(PY) benchmarks/run_all.py

soak: venv
	$(PY) benchmarks/bench_soak.py $(SOAK_ARGS)

lint: venv
	$(PY) -m pytest test/test_flake8.py test/test_pep257.py test/test_copyright.py

clean:
	rm -rf build install log .pytest_cache benchmarks/results/suite.json benchmarks/results/suite.md
