#!/usr/bin/env bash
# The whole test suite, as `make test` and CI run it (README: "make test").
#   1. the ros2 CLI kit and the Cyclone DDS RMW kit (../shared) start building in the
#      background (cached after the first time; the tests that need them wait for them),
#   2. lint and mypy, their own fast step (flake8, pep257, mypy side by side): a style error
#      fails in about a minute, before any DDS test starts,
#   3. every other test, TEST_WORKERS at a time (pytest-xdist): the DDS tests isolate
#      themselves (own ROS_DOMAIN_ID, ROS_HOME, localhost discovery, own namespaces).
# Extra pytest arguments: TEST_ARGS (e.g. TEST_ARGS="-k team").
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
# every process of the tests (the ros2 CLI's too) with single-threaded OpenBLAS, as the
# package's own processes run (region_tracking/__init__.py says why)
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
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
# the package byte-compiled once: with PYTHONDONTWRITEBYTECODE (as in CI) every process of the
# tests would compile the modules it imports again (~0.2 s CPU per robot process)
"$PY" -m compileall -q -j 0 region_tracking
echo "test.sh: lint and mypy"
"$PY" -m pytest -q -m linter -p no:cacheprovider -n 3 ${TEST_ARGS:-}
echo "test.sh: the tests, $WORKERS at a time"
status=0
"$PY" -m pytest -m "not linter" -n "$WORKERS" --dist loadgroup ${TEST_ARGS:-} || status=$?
if [ -n "$kits_pid" ]; then
  wait "$kits_pid" || true
fi
rm -rf "$logs"
exit "$status"
