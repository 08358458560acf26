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
The team over real DDS: detection -> goal_pose latency, and CPU per robot process at 1x.

Latency: one `robot` process (its four nodes, wall time, default config) on the sim world's
sensors, with the sim's own detections off. A probe publishes a tracker's detections
(robot frame, 5 Hz) of one static target that jumps between places 12 m apart at random
times, and times, on its own clock, the first goal_pose closer to the new place than to the
old one (detections -> tracker_adapter -> team/targets -> planner -> goal_pose). Every place
is inside the world, WORLD_MARGIN m from its edges: a place outside is dropped by the
adapter (out of bounds) and would be a jump no goal can answer.

CPU: the sim world (3 robots, 12 targets, 1x real time, /clock) and three `robot` processes
on sim time; CPU time from /proc over a window after warm-up, in percent of one core.

    python benchmarks/bench_team.py            # prints the rows
"""

import argparse
import json
import math
import os
import random
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)

from bench_robot import cpu_seconds as _cpu_seconds  # noqa: E402 - one /proc CPU reader

JUMPS = 40          # target jumps timed
JUMP_PERIOD = 1.5   # s between jumps, plus a random 0-0.5 s
#: The planner's and adapter's default bounds (config/*.yaml) and the margin kept from them, m.
WORLD = (0.0, 0.0, 50.0, 50.0)
WORLD_MARGIN = 3.0
CPU_WARMUP = 6.0    # s after every robot is up
CPU_WINDOW = 40.0   # s measured


def _percentile(values, q):
    ordered = sorted(values)
    if not ordered:
        return math.nan
    k = (len(ordered) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


def probe_latency(jumps: int, period: float) -> int:
    """Run as a child: publish detections, time goal_pose reactions, print JSON latencies."""
    from geometry_msgs.msg import Pose, PoseArray, PoseStamped
    from nav_msgs.msg import Odometry
    import rclpy
    from region_tracking.core.geometry import Pose2D, to_global
    from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS

    rclpy.init()
    node = rclpy.create_node('latency_probe', start_parameter_services=False)
    pub = node.create_publisher(PoseArray, '/robot1/detections', SENSOR_QOS)
    state = {'pose': None, 'target': None, 'old': None, 't0': None, 'latencies': []}
    # robot frame, m: ahead-left and ahead-right first; behind when ahead leaves the world
    places = [(6.0, 6.0), (6.0, -6.0), (-6.0, 6.0), (-6.0, -6.0)]

    def next_place(x, y, yaw):
        """Return the first place inside the world at least 8 m from the current target."""
        xmin, ymin, xmax, ymax = WORLD
        for world in (tuple(map(float, p)) for p in to_global(Pose2D(x, y, yaw), places)):
            inside = (xmin + WORLD_MARGIN <= world[0] <= xmax - WORLD_MARGIN
                      and ymin + WORLD_MARGIN <= world[1] <= ymax - WORLD_MARGIN)
            if inside and (state['target'] is None or math.dist(world, state['target']) >= 8.0):
                return world
        return None

    def on_odom(msg):
        p = msg.pose.pose.position
        q = msg.pose.pose.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        state['pose'] = (p.x, p.y, yaw)

    def on_goal(msg):
        if state['t0'] is None or state['target'] is None:
            return
        g = (msg.pose.position.x, msg.pose.position.y)
        new, old = state['target'], state['old']
        if old is None or math.dist(g, new) < math.dist(g, old):
            state['latencies'].append(time.monotonic() - state['t0'])
            state['t0'] = None

    node.create_subscription(Odometry, '/robot1/odometry/filtered', on_odom, SENSOR_QOS)
    node.create_subscription(PoseStamped, '/robot1/goal_pose', on_goal, RELIABLE_QOS)
    deadline = time.monotonic() + 90.0
    while state['pose'] is None and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
    next_jump, next_pub = time.monotonic(), 0.0
    jitter = random.Random(7)
    done = 0
    while time.monotonic() < deadline + 60.0:
        now = time.monotonic()
        if done > jumps and now >= next_jump:
            break                          # the last jump had its period to be answered
        if now >= next_jump and state['pose'] is not None:
            place = next_place(*state['pose'])
            if place is None:              # nowhere to jump from here: wait for the robot
                rclpy.spin_once(node, timeout_sec=0.01)
                continue
            state['old'] = state['target']
            state['target'] = place
            state['t0'] = now if done > 0 else None   # the first jump only primes the planner
            done += 1
            next_jump = now + period + jitter.uniform(0.0, 0.5)   # no phase lock to 2 Hz
            next_pub = 0.0
        if now >= next_pub and state['target'] is not None:
            x, y, yaw = state['pose']
            dx, dy = state['target'][0] - x, state['target'][1] - y
            c, s = math.cos(yaw), math.sin(yaw)
            msg = PoseArray()
            msg.header.stamp = node.get_clock().now().to_msg()
            msg.header.frame_id = 'base_link'
            pose = Pose()
            pose.position.x, pose.position.y = c * dx + s * dy, -s * dx + c * dy
            pose.orientation.w = 1.0
            msg.poses = [pose]
            pub.publish(msg)
            next_pub = now + 0.2
        rclpy.spin_once(node, timeout_sec=0.01)
    print('LATENCIES ' + json.dumps(state['latencies']), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def bench_latency(RosEnv):
    """Return the latency rows."""
    from region_tracking.tools.sim_team import robot_command, sim_command
    env = RosEnv()
    try:
        env.start(sim_command(['robot1'], 0, 0, 1.0, ['detections_rate:=0.0',
                                                      'publish_clock:=false'],
                              poses=[25.0, 25.0, 0.0]), name='sim')
        env.start(robot_command('robot1', 'global_max', sim_time=False), name='robot1')
        probe = env.start([os.path.abspath(__file__), '--latency-probe'], name='probe')
        probe.wait_exit(timeout=240)
        line = next((ln for ln in probe.lines if ln.startswith('LATENCIES ')), None)
        latencies = json.loads(line.split(' ', 1)[1]) if line else []
    finally:
        env.close()
    p50, p99 = _percentile(latencies, 0.5), _percentile(latencies, 0.99)
    slowest = ', '.join(f'{1e3 * v:.0f}' for v in sorted(latencies)[-3:])
    note = (f'{len(latencies)} of {JUMPS} jumps answered within {JUMP_PERIOD} s (slowest '
            f'{slowest} ms); the adapter broadcasts each detections message, the planner '
            f'replans on news (max_replan_rate 20 Hz, bursts of 2); {os.cpu_count()} CPUs, '
            f'load average {os.getloadavg()[0]:.1f} (shared machine)')
    return [
        {'name': 'detection -> goal_pose latency p50', 'value': p50 * 1e3, 'unit': 'ms',
         'goal': '', 'met': None, 'note': note},
        {'name': 'detection -> goal_pose latency p99', 'value': p99 * 1e3, 'unit': 'ms',
         'goal': '<= 50 ms', 'met': bool(p99 <= 0.05 and len(latencies) == JUMPS),
         'note': note},
    ]


#: Goal for each robot process of the 3-robot sim team at 1x, % of a core.
CPU_GOAL_PERCENT = 8.0


def bench_cpu(RosEnv):
    """Return the CPU rows."""
    from region_tracking.tools.sim_team import robot_command, robot_names, sim_command
    names = robot_names(3)
    env = RosEnv()
    try:
        sim = env.start(sim_command(names, 12, 0, 1.0), name='sim')
        robots = [env.start(robot_command(n, 'global_max'), name=n) for n in names]
        for robot in robots:
            robot.wait_for(r'goal \(', timeout=120)
        time.sleep(CPU_WARMUP)
        procs = robots + [sim]
        before = [_cpu_seconds(p.popen.pid) for p in procs]
        start = time.monotonic()
        time.sleep(CPU_WINDOW)
        wall = time.monotonic() - start
        after = [_cpu_seconds(p.popen.pid) for p in procs]
    finally:
        env.close()
    usage = [100.0 * (a - b) / wall for a, b in zip(after, before)]
    robot_usage = usage[:-1]
    load = os.getloadavg()[0]
    note = (f'per process {", ".join(f"{u:.1f}" for u in robot_usage)} %; '
            f'{os.cpu_count()} CPUs, load average {load:.1f} (shared machine)')
    return [
        {'name': 'CPU per robot process at 1x in the 3-robot sim team (mean of 3)',
         'value': statistics.mean(robot_usage), 'unit': '% of a core',
         'goal': f'<= {CPU_GOAL_PERCENT:g} % each',
         'met': bool(max(robot_usage) <= CPU_GOAL_PERCENT), 'note': note},
        {'name': 'CPU of sim_world at 1x (3 robots, 12 targets)', 'value': usage[-1],
         'unit': '% of a core', 'goal': '', 'met': None, 'note': ''},
    ]


def run(only: str = ''):
    """Run both measurements (or `only` one: 'latency', 'cpu'); return the rows."""
    from ros_harness import RosEnv
    rows = []
    if only in ('', 'latency'):
        rows += bench_latency(RosEnv)
    if only in ('', 'cpu'):
        rows += bench_cpu(RosEnv)
    return rows


def main():
    """Run as a benchmark, or as the latency probe child."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--latency-probe', action='store_true')
    parser.add_argument('--only', choices=('latency', 'cpu'), default='',
                        help='run one of the two measurements')
    args = parser.parse_args()
    if args.latency_probe:
        return probe_latency(JUMPS, JUMP_PERIOD)
    for row in run(args.only):
        print(row)
    return 0


if __name__ == '__main__':
    sys.exit(main())
