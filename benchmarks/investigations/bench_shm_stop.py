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
Stalls on Fast DDS shared-memory ports when a group of package processes stops at once.

Each cycle starts PROCESSES processes of the package runtime (region_tracking/runtime) on a fresh
domain: each publishes 2 KB messages at 100 Hz on 3 topics and subscribes to everyone's, so
shared-memory traffic is under way in every direction. Process 0 has 40 publishers and
destroys them 0.1 s apart at its stop, as the sim world's long teardown does. After a few
seconds every process gets SIGINT at the same moment (as `ros2 launch` stops a team). A
process is **stalled** when its stop took more than STALL_AFTER s longer than its own
teardown needs (a write blocked on a port whose interprocess mutex a process that has exited
still holds: `SharedMemManager::Port::try_push` -> `interprocess_mutex::lock`, which gives
up only after its timeout); a **deadline exit** is the package's own last resort (exit code
124, runtime/exit_deadline.py).

Two teardowns, alternated cycle by cycle:

- ``delete``: the package's teardown (runtime/teardown.py): the last node deletes the DDS
  participant, which closes its ports and joins its threads before the process ends; where
  the Fast DDS build needs it, the process's threads share one CPU meanwhile
  (runtime/affinity.py);
- ``spread``: the same with ``REGION_TRACKING_TEARDOWN_ONE_CPU=off``, the threads on every
  CPU: the wheels' Fast DDS participant deletion can then spin for ever against a discovery
  callback (docs/reliability.md, "Stops").

    python benchmarks/investigations/bench_shm_stop.py [--cycles 25] [--processes 8] [--out FILE]
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BENCHMARKS = os.path.dirname(HERE)
ROOT = os.path.dirname(BENCHMARKS)
sys.path.insert(0, ROOT)

from region_tracking.tools.processes import remove_orphan_shm  # noqa: E402

#: Publishers of process 0, destroyed one by one at its stop.
SLOW_PUBLISHERS = 40
#: Time between two of process 0's destructions, s (its teardown: about 4 s).
SLOW_STEP = 0.1
#: A stop this much longer than the process's own teardown is a stall, s.
STALL_AFTER = 1.5
#: Payload of every message: a serialized std_msgs/ByteMultiArray of 2000 bytes.
PAYLOAD = b'\x00\x01\x00\x00' + (2000).to_bytes(4, 'little') + b'x' * 2000


def child(index: int, processes: int, teardown: str, node_class: str) -> int:
    """One process: publishers at 100 Hz, subscriptions to every process's topics."""
    from rclpy.qos import QoSProfile
    from std_msgs.msg import ByteMultiArray
    from rclpy.node import Node
    from region_tracking.ros.guarded_node import GuardedNode
    from region_tracking.runtime.spin import run_node

    class Traffic(GuardedNode if node_class == 'guarded' else Node):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__(f'shm_stop_{index}')
            count = SLOW_PUBLISHERS if index == 0 else 3
            self.pubs = [self.create_publisher(ByteMultiArray, f'/shm_{index}_{k}',
                                               QoSProfile(depth=5)) for k in range(count)]
            for other in range(processes):
                for k in range(3):
                    self.create_subscription(ByteMultiArray, f'/shm_{other}_{k}',
                                             lambda data: None, QoSProfile(depth=5), raw=True)
            self.create_timer(0.01, self.tick)

        def tick(self) -> None:
            for pub in self.pubs[:3]:
                pub.publish(PAYLOAD)

        def destroy_node(self) -> None:
            if index == 0:
                for pub in self.pubs:
                    time.sleep(SLOW_STEP)
                    self.destroy_publisher(pub)
            super().destroy_node()

    if teardown == 'spread':        # read when the teardown starts (runtime/affinity.py)
        os.environ['REGION_TRACKING_TEARDOWN_ONE_CPU'] = 'off'
    return run_node(Traffic)


def native_stacks(pid: int) -> str:
    """Every thread's native stack of a running process (gdb), or why there are none."""
    try:
        return subprocess.run(['gdb', '-q', '-batch', '-p', str(pid), '-ex',
                               'thread apply all bt 30'], capture_output=True, text=True,
                              timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired) as error:
        return f'no native stacks: {error}'


def cycle(teardown: str, processes: int, domain: int, log_dir: str,
          node_class: str = 'guarded') -> tuple[list[float], list[int]]:
    """
    Start, let match, SIGINT all at once; return each process's stop time and exit code.

    A process still stopping STALL_AFTER s after its own teardown's time has its native
    stacks written beside its output in log_dir (kept for faulty processes only).
    """
    home = tempfile.mkdtemp(prefix='rt_bench_shm_stop_')
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_HOME=home,
               ROS_LOG_DIR=os.path.join(home, 'log'), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONPATH=ROOT)
    logs = [open(os.path.join(home, f'process_{i}.log'), 'w') for i in range(processes)]
    procs = [subprocess.Popen([sys.executable, os.path.abspath(__file__), '--child', str(i),
                               '--processes', str(processes), '--teardown', teardown,
                               '--node', node_class],
                              env=env, stdout=log, stderr=subprocess.STDOUT)
             for i, log in enumerate(logs)]
    time.sleep(6.0)
    start = time.monotonic()
    for proc in procs:
        proc.send_signal(signal.SIGINT)
    times: list = [None] * processes
    codes: list = [None] * processes
    stacks: dict = {}
    while None in codes and time.monotonic() - start < 40.0:
        for i, proc in enumerate(procs):
            if codes[i] is None and proc.poll() is not None:
                codes[i], times[i] = proc.returncode, time.monotonic() - start
            elif (codes[i] is None and i not in stacks
                  and time.monotonic() - start > own_teardown(i) + STALL_AFTER + 1.0):
                stacks[i] = native_stacks(proc.pid)
        time.sleep(0.02)
    for i, proc in enumerate(procs):
        if codes[i] is None:
            proc.kill()
            codes[i], times[i] = proc.wait(), 40.0
    for i, log in enumerate(logs):
        log.close()
        if i in stacks or codes[i] != 0:
            base = os.path.join(log_dir, f'{teardown}_{domain}_{int(start)}_{i}')
            shutil.copy(log.name, base + '.log')
            with open(base + '.stacks', 'w') as handle:
                handle.write(stacks.get(i, ''))
            print(f'  process {i}: output and stacks in {base}.*', flush=True)
    shutil.rmtree(home, ignore_errors=True)
    # What ended processes left in /dev/shm can hang the next cycle's processes at start-up
    # (SharedMemGlobal::open_port_internal): the metatraffic ports are alike on every domain.
    remove_orphan_shm()
    return times, codes


def own_teardown(index: int) -> float:
    """How long process index's own teardown takes, s."""
    return SLOW_PUBLISHERS * SLOW_STEP if index == 0 else 0.0


def stalled(times: list[float]) -> int:
    """Count the processes whose stop took STALL_AFTER s longer than their own teardown."""
    return sum(t > own_teardown(i) + STALL_AFTER for i, t in enumerate(times))


def measure(kinds: list[str], cycles: int, processes: int, log_dir: str,
            node_class: str = 'guarded', same_domain: bool = False) -> dict:
    """
    Run the cycles, the kinds alternated (so load changes hit them alike); count faults.

    Each cycle on a domain of its own, or (same_domain) each kind on one domain for all its
    cycles, so a cycle meets what the last one of its kind left in /dev/shm.
    """
    counts = {kind: collections.Counter() for kind in kinds}
    for c in range(cycles):
        for k, (kind, count) in enumerate(counts.items()):
            domain = 200 + k if same_domain else 160 + c % 40
            times, codes = cycle(kind, processes, domain, log_dir, node_class)
            count['cycles'] += 1
            count['processes'] += len(codes)
            count['stalled'] += stalled(times)
            count['cycles with a stall'] += bool(stalled(times))
            count['deadline exits'] += codes.count(124)
            count['other non-zero exits'] += sum(code not in (0, 124) for code in codes)
            print(f'cycle {c} {kind}: load {os.getloadavg()[0]:.1f}, stops '
                  + ' '.join(f'{t:.1f}' for t in times) + f' s, codes {codes}', flush=True)
    return {kind: dict(count) for kind, count in counts.items()}


def main(argv=None) -> int:
    """Alternate the teardowns for the cycles; print and append the counts to --out."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--child', type=int)
    parser.add_argument('--processes', type=int, default=8)
    parser.add_argument('--teardown', choices=('delete', 'spread'), default='delete')
    parser.add_argument('--cycles', type=int, default=25)
    parser.add_argument('--kinds', default='delete,spread')
    parser.add_argument('--node', choices=('guarded', 'rclpy'), default='guarded',
                        help="the nodes' class: the package's GuardedNode or rclpy's Node "
                        '(with its default QoS event handlers)')
    parser.add_argument('--same-domain', action='store_true',
                        help='each kind on one domain for all its cycles')
    parser.add_argument('--note', default='')
    parser.add_argument('--out', default=os.path.join(BENCHMARKS, 'results', 'shm_stop.json'))
    parser.add_argument('--log-dir', default=tempfile.gettempdir())
    args = parser.parse_args(argv)
    if args.child is not None:
        return child(args.child, args.processes, args.teardown, args.node)
    counts = measure(args.kinds.split(','), args.cycles, args.processes, args.log_dir,
                     args.node, args.same_domain)
    record = {'date': time.strftime('%Y-%m-%d %H:%M:%S'), 'processes': args.processes,
              'node': args.node, 'same_domain': args.same_domain, 'counts': counts,
              'note': args.note}
    print(json.dumps(record, indent=1))
    history = []
    if os.path.exists(args.out):
        with open(args.out) as handle:
            history = json.load(handle)['runs']
    with open(args.out, 'w') as handle:
        json.dump({'runs': history + [record]}, handle, indent=1)
        handle.write('\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
