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
Teardown on rclpy's EventsExecutor when a whole group of processes stops at once.

Each cycle starts PROCESSES processes on one fresh domain; each spins one node on the
package's executor (runtime/executor.py) with TOPICS publishers and TOPICS subscriptions on
shared topics, all matched with each other. After a few seconds every process gets SIGINT at
the same moment (as `ros2 launch` stops a team) and the exit codes are counted. Twice: with
rclpy's default QoS event handlers on every publisher and subscription (plain rclpy Node) and
without them (the package's GuardedNode). A crash is exit code -11 (SIGSEGV) or -6.

    python benchmarks/bench_teardown.py [--cycles 20] [--processes 8] [--topics 15]
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)


def child(handlers: str, topics: int, index: int) -> int:
    """One process: a node with matched publishers and subscriptions, spun until SIGINT."""
    from std_msgs.msg import String
    from rclpy.node import Node
    from region_tracking.nodes import runtime
    from region_tracking.ros.guarded_node import GuardedNode
    stop = runtime.init()
    cls = Node if handlers == 'default' else GuardedNode
    node = cls(f'teardown_{index}')
    pubs = [node.create_publisher(String, f'race_{k}', 10) for k in range(topics)]
    for k in range(topics):
        node.create_subscription(String, f'race_{k}', lambda msg: None, 10)
    message = String(data='x' * 64)

    def tick() -> None:
        for pub in pubs:
            pub.publish(message)
    node.create_timer(0.05, tick)
    print('up', flush=True)
    runtime.spin_nodes([node], stop)
    return 0


def cycle(handlers: str, processes: int, topics: int, domain: int) -> list[int]:
    """Start the processes, let them match, SIGINT all at once; return their exit codes."""
    home = tempfile.mkdtemp(prefix='rt_bench_teardown_')
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_HOME=home,
               ROS_LOG_DIR=os.path.join(home, 'log'), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONPATH=ROOT)
    procs = [subprocess.Popen([sys.executable, os.path.abspath(__file__), '--child', handlers,
                               '--topics', str(topics), '--index', str(i)], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
             for i in range(processes)]
    for proc in procs:
        proc.stdout.readline()
    time.sleep(4.0)
    for proc in procs:
        proc.send_signal(signal.SIGINT)
    codes = []
    for proc in procs:
        try:
            codes.append(proc.wait(timeout=30))
        except subprocess.TimeoutExpired:
            proc.kill()
            codes.append(proc.wait())
            codes[-1] = 'hung'
    return codes


def run() -> list:
    """Benchmark entry for run_all.py: 3 cycles of 8 processes, with and without handlers."""
    rows = []
    for kind in ('default', 'none'):
        counts: collections.Counter = collections.Counter()
        for c in range(3):
            counts.update(str(code) for code in cycle(kind, 8, 15, 150 + c))
        crashed = sum(v for k, v in counts.items() if k not in ('0',))
        rows.append({'name': f'teardown at a group stop, {kind} QoS event handlers '
                             '(24 processes)', 'value': crashed, 'unit': 'unclean exits',
                     'goal': '0' if kind == 'none' else '', 'met': (crashed == 0)
                     if kind == 'none' else None, 'note': json.dumps(dict(counts))})
    return rows


def main(argv=None) -> int:
    """Run the cycles for both handler settings; print and write the counts."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--child')
    parser.add_argument('--index', type=int, default=0)
    parser.add_argument('--cycles', type=int, default=20)
    parser.add_argument('--processes', type=int, default=8)
    parser.add_argument('--topics', type=int, default=15)
    parser.add_argument('--handlers', choices=('default', 'none', 'both'), default='both')
    parser.add_argument('--out', default=os.path.join(HERE, 'teardown.json'))
    args = parser.parse_args(argv)
    if args.child:
        return child(args.child, args.topics, args.index)
    kinds = ('default', 'none') if args.handlers == 'both' else (args.handlers,)
    result = {}
    for c in range(args.cycles):
        for kind in kinds:        # alternated, so load changes hit both alike
            codes = cycle(kind, args.processes, args.topics, 150 + c % 50)
            counts = result.setdefault(kind, collections.Counter())
            counts['processes'] += len(codes)
            counts.update(str(code) for code in codes)
            print(f'cycle {c} {kind}: {codes}', flush=True)
    table = {kind: dict(counts) for kind, counts in result.items()}
    table['date'] = time.strftime('%Y-%m-%d %H:%M:%S')
    table['setup'] = {'processes': args.processes, 'topics': args.topics,
                      'cycles': args.cycles, 'executor': os.environ.get(
                          'REGION_TRACKING_EXECUTOR', 'events')}
    with open(args.out, 'w', encoding='utf-8') as handle:
        json.dump(table, handle, indent=2)
    print(json.dumps(table, indent=2))
    return 0


if __name__ == '__main__':
    sys.exit(main())
