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
