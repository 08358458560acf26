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
CPU of one `robot` process (localizer, tracker_adapter, planner, navigator) at 1x.

The standard sensor set of one robot comes from the sim world (one robot, wall time, no
/clock): GPS 5 Hz, IMU 50 Hz, wheel odometry 50 Hz, a 360-beam scan 10 Hz and the tracker's
detections 5 Hz (12 targets). Three teammates (a probe in this file) publish team/pose and
team/targets (4 targets each) at 5 Hz. The robot runs its default config on wall time; its
CPU time is read from /proc over a window after warm-up, in percent of one core.

With --profile, py-spy samples the robot process over the window and the top functions (own
time and total time) are printed: that is the table in docs/performance.md.

    python benchmarks/bench_robot.py [--profile] [--window 30] [--executor events|single]
"""

import argparse
import collections
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)

WARMUP = 8.0        # s after the first goal
WINDOW = 20.0       # s measured
TEAMMATES = 3
GOAL_PERCENT = 8.0


def probe_teammates(count: int) -> int:
    """Run as a child: publish team/pose and team/targets of `count` teammates at 5 Hz."""
    from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped
    import rclpy
    from region_tracking.ros.qos import RELIABLE_QOS

    rclpy.init()
    node = rclpy.create_node('teammates_probe', start_parameter_services=False)
    names = [f'robot{i}' for i in range(2, 2 + count)]
    pubs = {n: (node.create_publisher(PoseWithCovarianceStamped, f'/{n}/team/pose',
                                      RELIABLE_QOS),
                node.create_publisher(PoseArray, f'/{n}/team/targets', RELIABLE_QOS))
            for n in names}
    start = time.monotonic()

    def tick():
        t = time.monotonic() - start
        stamp = node.get_clock().now().to_msg()
        for k, name in enumerate(names):
            cx, cy = 10.0 + 12.0 * k, 30.0
            pose = PoseWithCovarianceStamped()
            pose.header.stamp = stamp
            pose.header.frame_id = 'map'
            pose.pose.pose.position.x = cx + 2.0 * math.cos(0.1 * t + k)
            pose.pose.pose.position.y = cy + 2.0 * math.sin(0.1 * t + k)
            pose.pose.pose.orientation.w = 1.0
            cov = [0.0] * 36
            cov[0] = cov[7] = 0.04
            cov[35] = 0.01
            pose.pose.covariance = cov
            targets = PoseArray()
            targets.header = pose.header
            for j in range(4):
                p = Pose()
                p.position.x = cx + 4.0 * math.cos(0.2 * t + j * 1.57)
                p.position.y = cy + 4.0 * math.sin(0.2 * t + j * 1.57)
                p.orientation.w = 1.0
                targets.poses.append(p)
            pubs[name][0].publish(pose)
            pubs[name][1].publish(targets)

    node.create_timer(0.2, tick)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def cpu_seconds(pid: int) -> float:
    """Return user + system CPU time of a process (all its threads), s."""
    with open(f'/proc/{pid}/stat', encoding='ascii') as handle:
        fields = handle.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def sample_cpu(pid: int, window: float, profile: bool = False,
               prefix: str = 'profile_') -> dict:
    """
    Return {'cpu': % of a core, 'load': load averages, 'profile': top entries or None}.

    Measured over window s from /proc; with profile, py-spy samples the process meanwhile.
    """
    spy = raw = None
    if profile:
        raw = tempfile.mktemp(suffix='.txt', prefix=prefix)
        spy = subprocess.Popen(
            [os.path.join(os.path.dirname(sys.executable), 'py-spy'), 'record', '-p',
             str(pid), '-d', str(int(window)), '-r', '100', '-f', 'raw', '-o', raw,
             '--nonblocking'], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    before, start = cpu_seconds(pid), time.monotonic()
    time.sleep(window)
    after, wall = cpu_seconds(pid), time.monotonic() - start
    result = {'cpu': 100.0 * (after - before) / wall, 'load': os.getloadavg(),
              'profile': None}
    if spy is not None:
        spy.wait(timeout=window + 30)
        result['profile'] = (top_functions(raw, int(os.environ.get('BENCH_TOP', '12')))
                             if os.path.exists(raw) else None)
    return result


def _wait_line() -> str:
    """Return 'executors.py:N)', the frame of rclpy's blocking wait_set.wait() call."""
    import inspect
    from rclpy import executors
    lines, first = inspect.getsourcelines(executors.Executor._wait_for_ready_callbacks)
    for offset, text in enumerate(lines):
        if 'wait_set.wait(' in text:
            return f'executors.py:{first + offset})'
    return 'wait_set.wait'


def top_functions(raw_path: str, count: int = 12) -> tuple[list, list, int]:
    """
    Return (own, total, samples) from a py-spy raw (collapsed) file.

    own and total are [(percent of busy samples, function)] sorted, top `count`; a
    function's total counts a sample once even when it recurses. Samples inside rclpy's
    blocking wait (py-spy does not see that thread as idle) are not busy: left out.
    """
    own, total = collections.Counter(), collections.Counter()
    samples = 0
    waiting = _wait_line()
    with open(raw_path, encoding='utf-8') as handle:
        for line in handle:
            stack, _, n = line.rstrip('\n').rpartition(' ')
            if not stack:
                continue
            n = int(n)
            frames = stack.split(';')
            if frames[-1].endswith(waiting):
                continue
            samples += n
            own[_short(frames[-1])] += n
            for frame in {_short(f) for f in frames}:
                total[frame] += n
    if samples == 0:
        return [], [], 0

    def pick(counter):
        return [(100.0 * v / samples, k) for k, v in counter.most_common(count)]
    return pick(own), pick(total), samples


def _short(frame: str) -> str:
    """'fn (/long/path/pkg/mod.py:12)' -> 'fn (pkg/mod.py)'."""
    name, _, where = frame.partition(' (')
    path = where.rstrip(')').rsplit(':', 1)[0]
    parts = path.split('/')
    return f"{name} ({'/'.join(parts[-2:])})" if path else name


def measure(window: float = WINDOW, profile: bool = False, extra: tuple = (),
            sim_extra: tuple = (), executor: str = 'events') -> dict:
    """Run the scenario once; return {'cpu': percent, 'load': ..., 'profile': ...}."""
    from ros_harness import RosEnv
    from region_tracking.runtime.executor import EXECUTOR_ENV
    from region_tracking.tools.sim_team import robot_command, sim_command
    env = RosEnv()
    env.env[EXECUTOR_ENV] = executor   # the robot's executor (the sim's too)
    result = {}
    try:
        env.start(sim_command(['robot1'], 12, 3, 1.0,
                              ['publish_clock:=false', 'odom_rate:=50.0'] + list(sim_extra),
                              poses=[25.0, 10.0, 1.57]), name='sim')
        env.start([os.path.abspath(__file__), '--teammates', str(TEAMMATES)], name='team')
        robot = env.start(robot_command('robot1', 'global_max', list(extra), sim_time=False),
                          name='robot1')
        robot.wait_for(r'goal \(', timeout=120)
        robot.wait_for(r'teammate /robot4 heard', timeout=60)
        time.sleep(WARMUP)
        result.update(sample_cpu(robot.popen.pid, window, profile, 'robot_profile_'))
    finally:
        env.close()
    return result


def run() -> list:
    """Return the rows: the default EventsExecutor, and rclpy's SingleThreadedExecutor."""
    results = {kind: measure(executor=kind) for kind in ('events', 'single')}
    cpu, load = results['events']['cpu'], results['events']['load']
    single = results['single']['cpu']
    note = (f'GPS 5, IMU 50, odom 50, scan 10 (360 beams), detections 5 Hz; 3 teammates at '
            f'5 Hz; {WINDOW:g} s window; {os.cpu_count()} CPUs, load average {load[0]:.1f} '
            f'(shared machine)')
    return [{'name': 'CPU of one robot process at 1x, standard sensor set + 3 teammates',
             'value': cpu, 'unit': '% of a core', 'goal': f'<= {GOAL_PERCENT:g} %',
             'met': bool(cpu <= GOAL_PERCENT),
             'note': f'EventsExecutor (the default); {note}'},
            {'name': 'CPU of one robot process at 1x (SingleThreadedExecutor, same run)',
             'value': single, 'unit': '% of a core', 'goal': 'reference',
             'met': True,
             'note': f'REGION_TRACKING_EXECUTOR=single; single / events = {single / cpu:.2f}; '
                     f'load average {results["single"]["load"][0]:.1f}'}]


def main() -> int:
    """Run the benchmark (optionally profiled), or the teammates probe child."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--teammates', type=int, default=0)
    parser.add_argument('--profile', action='store_true')
    parser.add_argument('--window', type=float, default=WINDOW)
    parser.add_argument('-p', dest='params', action='append', default=[],
                        help='extra robot parameter name:=value')
    parser.add_argument('--executor', choices=('events', 'single'), default='events',
                        help='the robot process executor (REGION_TRACKING_EXECUTOR)')
    args = parser.parse_args()
    if args.teammates:
        return probe_teammates(args.teammates)
    result = measure(args.window, args.profile, tuple(args.params), executor=args.executor)
    print(f"robot CPU ({args.executor}) {result['cpu']:.2f} % of a core, load average "
          f"{result['load'][0]:.2f} {result['load'][1]:.2f}")
    if result.get('profile'):
        own, total, samples = result['profile']
        print(f'py-spy: {samples} busy samples at 100 Hz')
        print('| own % | function |\n|---|---|')
        for pct, name in own:
            print(f'| {pct:.1f} | `{name}` |')
        print('\n| total % | function |\n|---|---|')
        for pct, name in total:
            print(f'| {pct:.1f} | `{name}` |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
