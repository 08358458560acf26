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
The RMP keep-alive under planning load: `robot --with-driver` on a 1 km x 1 km grid.

The emulated RMP (tools/rmp_emulator.py's PtyEmulator, in this process) serves a pty; a
reader thread timestamps every command frame (0x0413) the driver writes, the moment it can be
read. A probe publishes the picture of a 50-robot team (49 teammates' team/pose and
team/targets at 5 Hz, 500 static targets over 1 km x 1 km) and robot1's odometry/filtered.
`robot --with-driver` (robot1, bounds 1 km, default config: plans at update_rate 2 Hz, each
plan about 15-25 ms of CPU) drives the emulator. Over the window: the intervals between
command frames against the keep-alive period (1 / keepalive_rate), p99 of |interval -
period| and the longest gap. Default: the driver as a child process of its own
(driver_process); the baseline: every node on one executor in one process. ``--runs N``
repeats the default; ``--beside`` runs a batch sweep (niced, one worker) beside it, as a
shared robot computer would.

    python benchmarks/bench_keepalive.py [--runs 10] [--beside] [--shared]
"""

import argparse
import math
import os
import select
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)

WINDOW = 30.0          # s of command frames measured
SIZE = 1000.0          # m, side of the grid
TEAMMATES = 49
TARGETS = 500
KEEPALIVE_RATE = 20.0  # Hz, config/rmp_driver.yaml
JITTER_GOAL_MS = 5.0
GAP_GOAL_MS = 300.0


def probe_team(size: float, teammates: int, targets: int) -> int:
    """Run as a child: the team picture of robot1's teammates and robot1's own pose."""
    from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped
    from nav_msgs.msg import Odometry
    import numpy as np
    import rclpy
    from region_tracking.ros.qos import RELIABLE_QOS

    rclpy.init()
    node = rclpy.create_node('team_probe', start_parameter_services=False)
    rng = np.random.default_rng(11)
    spots = rng.uniform(0.0, size, (targets, 2))
    places = rng.uniform(0.0, size, (teammates, 2))
    names = [f'robot{i}' for i in range(2, 2 + teammates)]
    pubs = [(node.create_publisher(PoseWithCovarianceStamped, f'/{n}/team/pose', RELIABLE_QOS),
             node.create_publisher(PoseArray, f'/{n}/team/targets', RELIABLE_QOS))
            for n in names]
    odom = node.create_publisher(Odometry, '/robot1/odometry/filtered', RELIABLE_QOS)
    cov = [0.0] * 36
    cov[0] = cov[7] = 0.09
    cov[35] = 0.01

    def team():
        stamp = node.get_clock().now().to_msg()
        for k, (pose_pub, targets_pub) in enumerate(pubs):
            pose = PoseWithCovarianceStamped()
            pose.header.stamp = stamp
            pose.header.frame_id = 'map'
            pose.pose.pose.position.x, pose.pose.pose.position.y = map(float, places[k])
            pose.pose.pose.orientation.w = 1.0
            pose.pose.covariance = cov
            msg = PoseArray()
            msg.header = pose.header
            for x, y in spots[k::teammates]:
                p = Pose()
                p.position.x, p.position.y = float(x), float(y)
                p.orientation.w = 1.0
                msg.poses.append(p)
            pose_pub.publish(pose)
            targets_pub.publish(msg)

    def own():
        msg = Odometry()
        msg.header.stamp = node.get_clock().now().to_msg()
        msg.header.frame_id = 'map'
        msg.child_frame_id = 'base_link'
        msg.pose.pose.position.x = msg.pose.pose.position.y = size / 2.0
        msg.pose.pose.orientation.w = 1.0
        msg.pose.covariance = cov
        odom.publish(msg)

    node.create_timer(0.2, team)
    node.create_timer(0.05, own)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def _instrument_priority() -> None:
    """
    Make the frame reader (this thread) a better clock than what it measures.

    The reader shares this process with the emulator's threads and the machine with the
    robot and the team probe: on a loaded machine its own wake-ups were late by up to 30 ms
    (the driver's keep-alive thread, measured inside, was 5-6 ms late at p99 in the same
    run). So it asks for real-time scheduling (else nice -10) and this process for a 0.5 ms
    switch interval; without the privilege it stays as it is (and the numbers include its
    delays).
    """
    from region_tracking.drivers.keepalive import (raise_thread_priority, shorten_switch_interval,
                                                   SWITCH_INTERVAL)
    shorten_switch_interval(SWITCH_INTERVAL)
    raise_thread_priority(20, -10)


def _timed_emulator():
    """Return a started PtyEmulator whose command frames are timestamped on arrival."""
    from region_tracking.core import rmp_protocol as rp
    from region_tracking.sim.rmp_base_model import RmpEmulator
    from region_tracking.tools.rmp_emulator import PtyEmulator

    class TimedPty(PtyEmulator):
        """A PtyEmulator fed by a thread that reads (and timestamps) the host's frames."""

        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.command_times: list[float] = []
            self._pending: list = []
            self._lock = threading.Lock()
            self._frames = rp.FrameReader('from_host')
            self._reader = threading.Thread(target=self._read_loop, daemon=True)
            self._reader.start()

        def _read_loop(self):
            _instrument_priority()
            while not self._stop.is_set():
                try:
                    ready, _, _ = select.select([self.master], [], [], 0.05)
                    if not ready:
                        continue
                    data = os.read(self.master, 4096)
                except BlockingIOError:
                    continue
                except OSError:
                    time.sleep(0.01)       # no process has the slave open yet
                    continue
                now = time.monotonic()
                msgs = self._frames.feed(data)
                with self._lock:
                    self.command_times.extend(now for m in msgs if m.can_id == rp.CMD_ID)
                    self._pending.extend(msgs)

        def read_messages(self):
            with self._lock:
                msgs, self._pending = self._pending, []
            return msgs

    return TimedPty(RmpEmulator(rp.rmp_type('rmp200'))).start()


def _percentile(values, q):
    ordered = sorted(values)
    if not ordered:
        return math.nan
    k = (len(ordered) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


#: The batch sweep run beside the robot with --beside (niced, one worker).
SWEEP = [sys.executable, '-m', 'region_tracking.experiments.cli', 'run', 'fig3', '--runs',
         '20', '--workers', '1', '--quiet', '--strategies', 'global_max']


def measure(driver_process: bool, window: float = WINDOW, executor: str = 'events',
            beside: bool = False) -> dict:
    """Run robot --with-driver on the emulator under the 1 km team; return frame statistics."""
    from bench_robot import cpu_seconds
    from ros_harness import RosEnv
    from region_tracking.runtime.executor import EXECUTOR_ENV
    from region_tracking.tools.sim_team import robot_command
    server = _timed_emulator()
    env = RosEnv()
    env.env[EXECUTOR_ENV] = executor
    sweep = None
    try:
        env.start([os.path.abspath(__file__), '--team'], name='team')
        args = robot_command('robot1', 'global_max', [
            f'bounds:=[0.0, 0.0, {SIZE}, {SIZE}]', f'port:={server.path}',
            f'driver_process:={str(driver_process).lower()}'], sim_time=False)
        args.insert(args.index('--ros-args'), '--with-driver')
        robot = env.start(args, name='robot1')
        robot.wait_for(rf'{TEAMMATES + 1} robot\(s\)', timeout=180)
        if beside:
            sweep = subprocess.Popen(['nice', '-n', '19'] + SWEEP, cwd=ROOT,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(3.0)
        pid = robot.popen.pid
        first = len(server.command_times)
        cpu0, start = cpu_seconds(pid), time.monotonic()
        time.sleep(window)
        cpu = 100.0 * (cpu_seconds(pid) - cpu0) / (time.monotonic() - start)
        times = list(server.command_times[first:])
        alive = robot.alive()
        plans = sum(1 for ln in robot.lines if 'planning failed' in ln)
    finally:
        if sweep is not None:
            sweep.kill()
            sweep.wait()
        env.close()
        server.stop()
    period = 1.0 / KEEPALIVE_RATE
    gaps = [b - a for a, b in zip(times, times[1:])]
    jitter = [abs(g - period) for g in gaps]
    return {'frames': len(times), 'rate': len(gaps) / max(times[-1] - times[0], 1e-9)
            if len(times) > 1 else 0.0,
            'p99_jitter_ms': 1e3 * _percentile(jitter, 0.99),
            'max_gap_ms': 1e3 * max(gaps) if gaps else math.inf,
            'cpu': cpu, 'alive': alive, 'failed_plans': plans,
            'load': os.getloadavg()[0]}


#: (driver_process, beside a sweep, what): the default first, then the alternatives.
CASES = ((True, False, 'driver in a child process of its own, idle machine'),
         (True, True, 'driver in a child process, a niced batch sweep beside'),
         (False, False, 'baseline: every node on one executor in one process'))


def _row_note(r: dict, what: str) -> str:
    return (f'{what}; {r["frames"]} frames in {WINDOW:g} s ({r["rate"]:.1f}/s, keepalive '
            f'{KEEPALIVE_RATE:g} Hz); robot process CPU {r["cpu"]:.0f} % of a core; 1 km x '
            f'1 km, {TEAMMATES + 1} robots, {TARGETS} targets, update_rate 2 Hz; '
            f'{os.cpu_count()} CPUs, load average {r["load"]:.1f} (shared machine)')


def run() -> list:
    """Return the rows: the default (idle and beside a sweep) and the one-process baseline."""
    rows = []
    for driver_process, beside, what in CASES:
        r = measure(driver_process, beside=beside)
        default = driver_process
        suffix = '' if default and not beside else f' ({what.split(": ", 1)[-1]})'
        rows.append({'name': 'keep-alive p99 jitter under 1 km planning' + suffix,
                     'value': r['p99_jitter_ms'], 'unit': 'ms',
                     'goal': f'<= {JITTER_GOAL_MS:g} ms' if default else '',
                     'met': bool(r['p99_jitter_ms'] <= JITTER_GOAL_MS) if default else None,
                     'note': _row_note(r, what)})
        rows.append({'name': 'keep-alive longest gap under 1 km planning' + suffix,
                     'value': r['max_gap_ms'], 'unit': 'ms',
                     'goal': f'<= {GAP_GOAL_MS:g} ms' if default else '',
                     'met': bool(r['max_gap_ms'] <= GAP_GOAL_MS) if default else None,
                     'note': _row_note(r, what)})
    return rows


def main() -> int:
    """Run the benchmark, or the team probe child."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--team', action='store_true')
    parser.add_argument('--shared', action='store_true', help='only the one-executor baseline')
    parser.add_argument('--window', type=float, default=WINDOW)
    parser.add_argument('--executor', choices=('events', 'single'), default='events')
    parser.add_argument('--runs', type=int, default=1)
    parser.add_argument('--beside', action='store_true', help='a batch sweep beside the robot')
    args = parser.parse_args()
    if args.team:
        return probe_team(SIZE, TEAMMATES, TARGETS)
    results = []
    for index in range(args.runs):
        r = measure(not args.shared, args.window, args.executor, args.beside)
        results.append(r)
        print(f'run {index + 1}: p99 jitter {r["p99_jitter_ms"]:.2f} ms, longest gap '
              f'{r["max_gap_ms"]:.1f} ms, {r["frames"]} frames, load {r["load"]:.1f}',
              flush=True)
    worst = max(r['p99_jitter_ms'] for r in results)
    print(f'{len(results)} runs: p99 jitter {min(r["p99_jitter_ms"] for r in results):.2f}-'
          f'{worst:.2f} ms (goal <= {JITTER_GOAL_MS:g} in every run: '
          f'{"met" if worst <= JITTER_GOAL_MS else "not met"}), longest gap '
          f'{max(r["max_gap_ms"] for r in results):.1f} ms')
    return 0


if __name__ == '__main__':
    sys.exit(main())
