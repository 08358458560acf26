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
CPU of the sim_world node at 1x with 10 robots and 100 targets, every robot's full sensor set.

sim_world (default config: GPS 5 Hz, IMU 50 Hz, odometry 20 Hz, 360-beam scan 10 Hz,
detections 5 Hz, ground truth 5 Hz per robot, /clock, markers) runs at real_time_factor 1
with robots robot1..robot10 spread over the default world; no robot process runs (the robots
stand still: the sensors are simulated and published all the same). A subscriber process
takes every robot's scan (the largest message) and /clock, from which it checks that the
sim keeps 1x. CPU time of the sim process from /proc over a window after warm-up.

With --profile, py-spy samples the sim over the window and the top functions are printed
(what limits it; docs/performance.md).

    python benchmarks/bench_sim_world.py [--profile]
"""

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, HERE)
sys.path.insert(0, ROOT)

ROBOTS = 10
TARGETS = 100
WARMUP = 8.0
WINDOW = 20.0
GOAL_PERCENT = 30.0


def probe_listen(robots: int) -> int:
    """Run as a child: take every robot's scan; print the sim's real-time factor every 5 s."""
    import rclpy
    from region_tracking.ros.qos import SENSOR_QOS
    from sensor_msgs.msg import LaserScan
    rclpy.init()
    node = rclpy.create_node('sim_listener', start_parameter_services=False)
    from rosgraph_msgs.msg import Clock
    state = {'first': None, 'last': None}

    def on_clock(msg):
        now = (time.monotonic(), msg.clock.sec + 1e-9 * msg.clock.nanosec)
        if state['first'] is None:
            state['first'] = now
        state['last'] = now

    def report():
        (w0, s0), (w1, s1) = state['first'] or (0, 0), state['last'] or (0, 0)
        print(f'RTF {(s1 - s0) / max(w1 - w0, 1e-9):.3f}', flush=True)
        state['first'] = state['last']

    for i in range(1, robots + 1):
        node.create_subscription(LaserScan, f'/robot{i}/scan', lambda m: None, SENSOR_QOS)
    node.create_subscription(Clock, '/clock', on_clock, 10)
    node.create_timer(5.0, report)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def measure(window: float = WINDOW, profile: bool = False) -> dict:
    """Run the sim world; return {'cpu', 'load', 'profile'}."""
    from bench_robot import sample_cpu
    from ros_harness import RosEnv
    from region_tracking.tools.sim_team import robot_names, sim_command
    env = RosEnv()
    result = {}
    try:
        sim = env.start(sim_command(robot_names(ROBOTS), TARGETS, 5, 1.0), name='sim')
        sim.wait_for(r'sim_world: ', timeout=120)
        listen = env.start([os.path.abspath(__file__), '--listen', str(ROBOTS)], name='listen')
        time.sleep(WARMUP)
        result.update(sample_cpu(sim.popen.pid, window, profile, 'sim_profile_'))
        result['alive'] = sim.alive()
        rates = [float(ln.split()[1]) for ln in listen.lines if ln.startswith('RTF ')]
        result['rtf'] = min(rates[1:]) if len(rates) > 1 else float('nan')
    finally:
        env.close()
    return result


def run() -> list:
    """Return the benchmark row."""
    r = measure()
    return [{'name': f'CPU of sim_world at 1x ({ROBOTS} robots, {TARGETS} targets, full '
                     'sensor set)', 'value': r['cpu'], 'unit': '% of a core',
             'goal': f'<= {GOAL_PERCENT:g} %', 'met': bool(r['cpu'] <= GOAL_PERCENT),
             'note': f'per robot GPS 5, IMU 50, odom 20, scan 10 (360 beams), detections 5, '
                     f'truth 5 Hz; a listener takes every scan; slowest 5 s of /clock '
                     f'{r["rtf"]:.2f}x real time; {WINDOW:g} s window; '
                     f'{os.cpu_count()} CPUs, load average {r["load"][0]:.1f} (shared machine)'}]


def main() -> int:
    """Run the benchmark (optionally profiled), or the listener child."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--listen', type=int, default=0)
    parser.add_argument('--profile', action='store_true')
    parser.add_argument('--window', type=float, default=WINDOW)
    args = parser.parse_args()
    if args.listen:
        return probe_listen(args.listen)
    r = measure(args.window, args.profile)
    print(f"sim_world CPU {r['cpu']:.2f} % of a core, {r['rtf']:.2f}x real time, "
          f"load average {r['load'][0]:.2f}")
    if r.get('profile'):
        own, total, samples = r['profile']
        print(f'py-spy: {samples} busy samples at 100 Hz')
        print('| own % | function |\n|---|---|')
        for pct, name in own:
            print(f'| {pct:.1f} | `{name}` |')
        print('\n| total % | function |\n|---|---|')
        for pct, name in total[:25]:
            print(f'| {pct:.1f} | `{name}` |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
