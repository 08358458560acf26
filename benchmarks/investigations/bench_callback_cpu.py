# Copyright 2026 The region_tracking Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Where a robot process's CPU goes: thread CPU time of every callback and every publish.

Runs the 3-robot sim team of bench_team (12 targets, 1x, sim time); robot1 runs under this
file, which wraps every callback its nodes create (GuardedNode's guard) and rclpy's
`Publisher.publish` with `time.thread_time()` and writes the sums every 2 s. Over a window
after warm-up it prints, per callback: share of a core, calls per second, CPU per call; and
the process's whole CPU beside them (/proc). A callback that publishes to the same
process's subscriptions (runtime/same_process.py) includes their callbacks, which are also
listed on their own: the rows overlap and do not add up to the process.

    python benchmarks/investigations/bench_callback_cpu.py [--window 30] [--out FILE]

Rows go to benchmarks/results/callback_cpu.json (one JSON line per run).
"""

from __future__ import annotations

import argparse
import collections
import datetime
import json
import os
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BENCHMARKS = os.path.dirname(HERE)
ROOT = os.path.dirname(BENCHMARKS)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)
sys.path.insert(0, BENCHMARKS)

RESULTS = os.path.join(BENCHMARKS, 'results', 'callback_cpu.json')
SUMS_ENV = 'REGION_TRACKING_CALLBACK_CPU_FILE'
WARMUP = 6.0      # s after every robot planned
DUMP_PERIOD = 2.0


def _timed(cpu: collections.Counter, calls: collections.Counter, key: str, function,
           *args, **kwargs):
    """Call function, charging its thread CPU time and the call to key."""
    start = time.thread_time()
    try:
        return function(*args, **kwargs)
    finally:
        cpu[key] += time.thread_time() - start
        calls[key] += 1


def _account(cpu: collections.Counter, calls: collections.Counter, key: str, function):
    return lambda *args, **kwargs: _timed(cpu, calls, key, function, *args, **kwargs)


def run_accounted_robot(path: str) -> int:
    """Run the robot process (argv as `robot`'s) with its callbacks and publishes accounted."""
    import inspect

    import rclpy.publisher
    from region_tracking.nodes import robot
    from region_tracking.ros import guarded_node as guard

    cpu: collections.Counter = collections.Counter()
    calls: collections.Counter = collections.Counter()
    plain, with_info = guard.GuardedNode._guard, guard.GuardedNode._guard_with_info

    def _guard(node, callback, what, *args, **kwargs):
        key = f'{node.get_name()}: {what}'
        return plain(node, _account(cpu, calls, key, callback), what, *args, **kwargs)

    def _guard_with_info(node, callback, what):
        accounted = _account(cpu, calls, f'{node.get_name()}: {what}', callback)
        setattr(accounted, '__signature__', inspect.signature(callback))
        return with_info(node, accounted, what)

    guard.GuardedNode._guard = _guard
    guard.GuardedNode._guard_with_info = _guard_with_info
    publish = rclpy.publisher.Publisher.publish

    def accounted_publish(self, msg):
        return _timed(cpu, calls, f'publish {self.topic_name}', publish, self, msg)

    rclpy.publisher.Publisher.publish = accounted_publish

    def dump() -> None:
        while True:
            time.sleep(DUMP_PERIOD)
            snapshot = {'t': time.monotonic(), 'cpu': dict(cpu), 'calls': dict(calls)}
            with open(path + '.tmp', 'w', encoding='utf-8') as out:
                json.dump(snapshot, out)
            os.replace(path + '.tmp', path)

    threading.Thread(target=dump, daemon=True).start()
    return robot.main()


def _read(path: str) -> dict:
    with open(path, encoding='utf-8') as handle:
        return json.load(handle)


def measure(window: float) -> dict:
    """Run the team, robot1 accounted; return its rows and its whole CPU over the window."""
    from bench_robot import cpu_seconds
    from ros_harness import RosEnv
    from region_tracking.tools.sim_team import robot_command, robot_names, sim_command

    names = robot_names(3)
    env = RosEnv()
    sums = os.path.join(tempfile.mkdtemp(prefix='rt_callback_cpu_'), 'sums.json')
    try:
        sim = env.start(sim_command(names, 12, 0, 1.0), name='sim')
        robots = []
        for name in names:
            args = robot_command(name, 'global_max')
            if name == names[0]:
                args = [os.path.abspath(__file__), '--robot'] + args[2:]
            robots.append(env.start(args, name=name, env={SUMS_ENV: sums}))
        for robot in robots:
            robot.wait_for(r'goal \(', timeout=180)
        time.sleep(WARMUP + DUMP_PERIOD)
        before, cpu_before = _read(sums), cpu_seconds(robots[0].popen.pid)
        time.sleep(window)
        after, cpu_after = _read(sums), cpu_seconds(robots[0].popen.pid)
        assert sim.alive(), sim.output[-2000:]
    finally:
        env.close()
    span = after['t'] - before['t']
    rows = []
    for key, total in after['cpu'].items():
        used = total - before['cpu'].get(key, 0.0)
        count = after['calls'][key] - before['calls'].get(key, 0)
        rows.append({'what': key, 'core_percent': 100.0 * used / span,
                     'per_second': count / span, 'us_per_call': 1e6 * used / max(count, 1)})
    rows.sort(key=lambda row: -row['core_percent'])
    return {'process_core_percent': 100.0 * (cpu_after - cpu_before) / span,
            'window_s': span, 'rows': rows}


def main() -> int:
    """Measure once, print the table and append it to the results file."""
    if len(sys.argv) > 1 and sys.argv[1] == '--robot':
        del sys.argv[1]
        return run_accounted_robot(os.environ[SUMS_ENV])
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--window', type=float, default=30.0, help='measured window, s')
    parser.add_argument('--out', default=RESULTS)
    args = parser.parse_args()
    result = measure(args.window)
    print(f'robot1: {result["process_core_percent"]:.2f} % of a core over '
          f'{result["window_s"]:.0f} s (load {os.getloadavg()[0]:.1f})')
    print('| callback or publish | % of a core | calls/s | us per call |')
    print('|---|---|---|---|')
    for row in result['rows']:
        if row['per_second'] > 0:
            print(f'| {row["what"]} | {row["core_percent"]:.3f} | {row["per_second"]:.1f} | '
                  f'{row["us_per_call"]:.0f} |')
    with open(args.out, 'a', encoding='utf-8') as out:
        out.write(json.dumps({
            'date': datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds'),
            'load': os.getloadavg()[0], **result}) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
