#!/usr/bin/env bash
# The whole test suite, as `make test` and CI run it (README: "make test").
#   1. the ros2 CLI kit and the Cyclone DDS RMW kit (../shared) start building in the
#      background (cached after the first time; the tests that need them wait for them),
#   2. lint and mypy, their own fast step (flake8, pep257, mypy side by side), beside
#   3. every other test, TEST_WORKERS at a time (pytest-xdist): the DDS tests isolate
#      themselves (own ROS_DOMAIN_ID, ROS_HOME, localhost discovery, own namespaces).
#   Lint runs niced: its CPU (about 50 s) fills the tests' idle time instead of adding a
#   minute before them; its verdict comes within a few minutes, and a style error stops the
#   tests then (SIGINT: they tear down) and is the run's result.
# Extra pytest arguments: TEST_ARGS (e.g. TEST_ARGS="-k team").
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
WORKERS=${TEST_WORKERS:-4}
SHARED=$(cd .. && pwd)/shared
logs=$(mktemp -d)
kits_pid=
if [ -d "$SHARED" ]; then
  (
    for kit in ros2-cli rmw-cyclonedds; do
      if [ -f "$SHARED/$kit/build.sh" ]; then
        bash "$SHARED/$kit/build.sh" "$PY" > "$logs/$kit.out" 2> "$logs/$kit.err" \
          || echo "test.sh: the $kit kit failed to build (the tests that need it say why)" >&2
      fi
    done
  ) &
  kits_pid=$!
fi
# Job control: each background job is a process group of its own whose SIGINT is not
# ignored, so the tests (workers and the processes they started) can be stopped as one.
set -m
lint_pid=
tests_pid=
stop_jobs() {
  for pid in $tests_pid $lint_pid; do kill -INT -- "-$pid" 2>/dev/null || true; done
}
trap 'stop_jobs; wait; exit 130' INT TERM
echo "test.sh: lint and mypy, beside the tests"
nice -n 10 "$PY" -m pytest -q -m linter -p no:cacheprovider -n 3 ${TEST_ARGS:-} \
  > "$logs/lint.out" 2>&1 &
lint_pid=$!
echo "test.sh: the tests, $WORKERS at a time"
"$PY" -m pytest -m "not linter" -n "$WORKERS" --dist loadgroup ${TEST_ARGS:-} &
tests_pid=$!
lint_status=0
wait "$lint_pid" || lint_status=$?
lint_pid=
echo "test.sh: lint and mypy finished (exit $lint_status):"
cat "$logs/lint.out"
if [ "$lint_status" -ne 0 ] && [ "$lint_status" -ne 5 ]; then   # 5: TEST_ARGS left no linter
  echo "test.sh: lint or mypy failed: stopping the tests" >&2
  stop_jobs
  wait "$tests_pid" || true
  rm -rf "$logs"
  exit "$lint_status"
fi
status=0
wait "$tests_pid" || status=$?
tests_pid=
if [ -n "$kits_pid" ]; then
  wait "$kits_pid" || true
fi
rm -rf "$logs"
exit "$status"
