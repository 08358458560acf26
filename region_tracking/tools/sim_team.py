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
Run the simulated team: the sim world plus N robot processes on sim time, then the result.

    python -m region_tracking.tools.sim_team [--robots 3] [--targets 12] [--duration 120]
        [--strategy NAME] [--seed 0]
        [--real-time-factor 1.0] [--output DIR] [--no-record] [--no-report]
        [--sim-param NAME:=VALUE]... [--robot-param NAME:=VALUE]...
        [--live [--host 127.0.0.1] [--port 8765]]

Every robot (robot1..robotN) is its own `robot` process (nodes/robot.py) under its namespace
with use_sim_time; the sim world publishes /clock. The run lasts --duration simulated seconds
counted from the moment every robot broadcasts team/pose. At the end the Observation (Eq. 1,
core/metrics.py) over that window is printed, with the sim's own running value since its
start; the team's topics are recorded (tools/record.py) into DIR/bag and drawn
(tools/report.py) into DIR/bag_report/index.html unless told not to. Child logs go to
DIR/logs/. The same ROS_DOMAIN_ID as the caller is used. With --live, a live view
(tools/live_view.py) serves the team to Foxglove while it runs; its address is printed.
"""

from __future__ import annotations

import argparse
import datetime
import functools
import json
import math
import os
import subprocess
import sys
import time
from typing import Optional, Sequence

from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
import rclpy
from region_tracking.core.metrics import observation
from region_tracking.core.planner import STRATEGIES
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS
from region_tracking.runtime.executor import make_executor
from region_tracking.runtime.exit import finish
from region_tracking.runtime.stop import init
from region_tracking.runtime.teardown import teardown
from region_tracking.tools.processes import stop_process
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64, Int32

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIM_MODULE = 'region_tracking.nodes.sim_world_node'
ROBOT_MODULE = 'region_tracking.nodes.robot'
RECORD_MODULE = 'region_tracking.tools.record'
LIVE_MODULE = 'region_tracking.tools.live_view'
WORLD = (0.0, 0.0, 50.0, 50.0)


def config_file(name: str) -> Optional[str]:
    """Return config/<name> of the source tree or installed share directory, if it exists."""
    candidates = [os.path.join(ROOT, 'config', name)]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(os.path.join(get_package_share_directory('region_tracking'),
                                       'config', name))
    except (ImportError, LookupError, OSError, ValueError):
        pass
    return next((c for c in candidates if os.path.isfile(c)), None)


def robot_names(count: int, first: int = 1) -> list[str]:
    """Return ['robot1', ..., 'robotN'] (numbering from first)."""
    return [f'robot{i}' for i in range(first, first + count)]


def start_poses(count: int, bounds: Sequence[float] = WORLD) -> list[float]:
    """Return flat [x, y, yaw, ...]: robots spread along the southern edge, facing north."""
    x0, y0, x1, y1 = bounds
    width = (x1 - x0) / max(count, 1)
    return [v for i in range(count)
            for v in (x0 + (i + 0.5) * width, y0 + 0.2 * (y1 - y0), math.pi / 2)]


def _fmt_list(values) -> str:
    return '[' + ', '.join(str(v) if isinstance(v, str) else repr(float(v))
                           for v in values) + ']'


def sim_command(names: Sequence[str], targets: int, seed: int, real_time_factor: float,
                extra: Sequence[str] = (), poses: Optional[Sequence[float]] = None) -> list:
    """Return the argument list (after the interpreter) that starts the sim world."""
    args = ['-m', SIM_MODULE, '--ros-args']
    path = config_file('sim_world.yaml')
    if path:
        args += ['--params-file', path]
    poses = start_poses(len(names)) if poses is None else poses
    # frame_prefix: robot1/odom, robot1/base_link, as the robots' own nodes name them (TF)
    args += ['-p', 'publish_clock:=true', '-p', 'frame_prefix:=true',
             '-p', f'robot_names:={_fmt_list(names)}',
             '-p', f'robot_poses:={_fmt_list(poses)}', '-p', f'num_targets:={int(targets)}',
             '-p', f'seed:={int(seed)}', '-p', f'real_time_factor:={float(real_time_factor)}']
    for item in extra:
        args += ['-p', item]
    return args


def robot_command(name: str, strategy: str, extra: Sequence[str] = (),
                  sim_time: bool = True) -> list:
    """Return the argument list (after the interpreter) that starts robot `name`."""
    args = ['-m', ROBOT_MODULE, '--ros-args', '-r', f'__ns:=/{name}', '-r', 'map:=/map',
            '-p', f'use_sim_time:={str(sim_time).lower()}', '-p', f'strategy:={strategy}']
    for item in extra:
        args += ['-p', item]
    return args


def live_command(names: Sequence[str], host: str, port: int,
                 sim_params: Sequence[str] = ()) -> list:
    """
    Return the argument list (after the interpreter) that starts the live view on sim time.

    The world bounds and sensing range it draws follow --sim-param world_bounds:=[...] and
    sensing_range:=R when given (else the sim's defaults).
    """
    import yaml
    values = dict(item.split(':=', 1) for item in sim_params)
    bounds = yaml.safe_load(values.get('world_bounds', '')) or WORLD
    args = ['-m', LIVE_MODULE, '--namespaces', *names, '--host', host, '--port', str(int(port)),
            '--bounds', *(repr(float(v)) for v in bounds)]
    if 'sensing_range' in values:
        args += ['--sensing-range', repr(float(values['sensing_range']))]
    return args + ['--time', 'stamps']    # sim time from the stamps: no /clock callbacks


def wait_for_line(child: 'Child', prefix: str, timeout: float) -> Optional[str]:
    """Return the first line of child's log that starts with prefix (None: exited/timeout)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if child.log_path and os.path.exists(child.log_path):
            with open(child.log_path, encoding='utf-8', errors='replace') as handle:
                for line in handle:
                    if line.startswith(prefix):
                        return line.strip()
        if not child.alive():
            return None
        time.sleep(0.1)
    return None


def record_command(output: str) -> list:
    """Return the argument list (after the interpreter) that records the team on sim time."""
    return ['-m', RECORD_MODULE, '-o', output, '--ros-args', '-p', 'use_sim_time:=true']


class Child:
    """A child process of the launcher, its output in a log file."""

    def __init__(self, name: str, args: list, log_dir: Optional[str]) -> None:
        self.name = name
        self.log_path = os.path.join(log_dir, name + '.log') if log_dir else None
        out = open(self.log_path, 'w', encoding='utf-8') if self.log_path else None
        self.popen = subprocess.Popen([sys.executable] + list(args), stdout=out,
                                      stderr=subprocess.STDOUT if out else None,
                                      stdin=subprocess.DEVNULL, cwd=ROOT)
        if out:
            out.close()

    def alive(self) -> bool:
        """Return True while the process runs."""
        return self.popen.poll() is None

    def stop(self, grace: float = 10.0) -> Optional[int]:
        """SIGINT, then SIGTERM, then SIGKILL (+ shm clean-up); return the exit code."""
        return stop_process(self.popen, grace)

    def tail(self, lines: int = 20) -> str:
        """Return the last lines of the log."""
        if not self.log_path or not os.path.exists(self.log_path):
            return ''
        with open(self.log_path, encoding='utf-8', errors='replace') as handle:
            return ''.join(handle.readlines()[-lines:])


class RunningObservation:
    """
    Eq. 1 accumulated sample by sample, in constant memory.

    A sample (t, n(t), N(t)) weighs its fraction n/N by the time to the next sample; samples
    before ``since`` (or with N = 0) do not count. (The launcher used to keep every sample in
    a list and re-read it every 10 s: ~6 MB and growing CPU per hour of run.)
    """

    def __init__(self) -> None:
        self.since: Optional[float] = None
        self.begin(None)

    def begin(self, since: Optional[float]) -> None:
        """Start counting from sim time since (None: from the first sample)."""
        self.since = since
        self._prev: Optional[tuple[float, float]] = None
        self._weighted = self._duration = 0.0
        self.rows = 0

    def add(self, t: float, n: int, total: int) -> None:
        """Add the sample n(t) of total targets at sim time t."""
        if total <= 0 or (self.since is not None and t < self.since):
            return
        if self._prev is not None and t >= self._prev[0]:
            self._weighted += self._prev[1] * (t - self._prev[0])
            self._duration += t - self._prev[0]
        self._prev = (t, n / total)
        self.rows += 1

    def value(self) -> Optional[float]:
        """Return the Observation (percent) so far, None before two samples."""
        if self.rows < 2:
            return None
        return observation([self._weighted / self._duration], [self._duration]) \
            if self._duration > 0.0 else 0.0


class Monitor(GuardedNode):
    """Watch /clock, the sim's Observation, the true target count and every robot's pose."""

    def __init__(self, names: Sequence[str]) -> None:
        super().__init__('sim_team_monitor', start_parameter_services=False)
        self.clock: Optional[float] = None
        self.sim_observation: Optional[float] = None
        self.num_targets: Optional[int] = None
        self.running = RunningObservation()
        self.seen: set[str] = set()
        self.create_subscription(Clock, '/clock', self._on_clock, 10)
        self.create_subscription(Float64, '/sim/observation', self._on_obs, RELIABLE_QOS)
        self.create_subscription(Int32, '/sim/observed_count', self._on_count, RELIABLE_QOS)
        self.create_subscription(PoseArray, '/sim/targets', self._on_targets, SENSOR_QOS)
        for name in names:
            self.create_subscription(PoseWithCovarianceStamped, f'/{name}/team/pose',
                                     functools.partial(self._on_pose, name), RELIABLE_QOS)

    def _on_pose(self, name: str, _msg: PoseWithCovarianceStamped) -> None:
        self.seen.add(name)

    def sim_time(self) -> float:
        """Return the last /clock (s), -inf before the first."""
        return -math.inf if self.clock is None else self.clock

    def _on_clock(self, msg: Clock) -> None:
        self.clock = msg.clock.sec + msg.clock.nanosec * 1e-9

    def _on_obs(self, msg: Float64) -> None:
        if math.isfinite(msg.data):
            self.sim_observation = float(msg.data)

    def _on_targets(self, msg: PoseArray) -> None:
        self.num_targets = len(msg.poses)

    def _on_count(self, msg: Int32) -> None:
        if self.clock is not None and self.num_targets is not None:
            self.running.add(self.clock, int(msg.data), self.num_targets)

    def begin(self, start: float) -> None:
        """Count the Observation from sim time start on (forget what came before)."""
        self.running.begin(start)

    def observation_since(self, start: float) -> Optional[float]:
        """Return Eq. 1 (percent) over the samples from sim time start on."""
        if self.running.since != start:
            self.running.begin(start)
        return self.running.value()


def parse_args(argv: list[str]) -> argparse.Namespace:
    """Parse the command line."""
    parser = argparse.ArgumentParser(prog='sim_team', description=__doc__.strip().splitlines()[0])
    parser.add_argument('--robots', type=int, default=3, help='team size N (>= 1)')
    parser.add_argument('--targets', type=int, default=12, help='targets at start (>= 0)')
    parser.add_argument('--duration', type=float, default=120.0,
                        help='simulated seconds, counted once every robot is up')
    parser.add_argument('--strategy', default=STRATEGIES[0], choices=STRATEGIES)
    parser.add_argument('--seed', type=int, default=0, help='sim seed (same seed, same targets)')
    parser.add_argument('--real-time-factor', type=float, default=1.0,
                        help='simulated seconds per wall second')
    parser.add_argument('--output', default='', help='directory for bag, report and logs '
                        '(default: output/sim_team_<time>)')
    parser.add_argument('--no-record', action='store_true', help='do not write a bag')
    parser.add_argument('--no-report', action='store_true', help='do not draw the report')
    parser.add_argument('--sim-param', action='append', default=[], metavar='NAME:=VALUE',
                        help='extra sim_world parameter (repeatable)')
    parser.add_argument('--robot-param', action='append', default=[], metavar='NAME:=VALUE',
                        help='extra parameter for every robot node (repeatable)')
    parser.add_argument('--startup-timeout', type=float, default=120.0,
                        help='wall seconds to wait for every robot to broadcast team/pose')
    parser.add_argument('--live', action='store_true',
                        help='serve the team live to Foxglove while it runs (live_view)')
    parser.add_argument('--host', default='127.0.0.1',
                        help='--live: address to bind (0.0.0.0 opens it to the network)')
    parser.add_argument('--port', type=int, default=8765, help='--live: TCP port')
    args = parser.parse_args(argv)
    if args.robots < 1 or args.targets < 0 or not args.duration > 0 or \
            not 0.1 <= args.real_time_factor <= 100.0:
        parser.error('need --robots >= 1, --targets >= 0, --duration > 0, '
                     '0.1 <= --real-time-factor <= 100')
    for item in args.sim_param + args.robot_param:
        if ':=' not in item:
            parser.error(f'parameters are NAME:=VALUE, got {item!r}')
    return args


def run(args: argparse.Namespace) -> dict:
    """Run the team as the arguments say; return the result (also printed as JSON)."""
    stamp = datetime.datetime.now().strftime('%Y%m%d_%H%M%S')
    output = os.path.abspath(args.output or os.path.join(ROOT, 'output', f'sim_team_{stamp}'))
    logs = os.path.join(output, 'logs')
    os.makedirs(logs, exist_ok=True)
    bag = os.path.join(output, 'bag')
    names = robot_names(args.robots)
    result = {'robots': args.robots, 'targets': args.targets, 'strategy': args.strategy,
              'seed': args.seed, 'duration': args.duration, 'observation': None,
              'sim_observation': None, 'bag': None, 'report': None, 'output': output,
              'lost': []}
    stop = init(['sim_team'], deadline=False)   # its children have theirs
    monitor = Monitor(names)
    executor = make_executor()
    executor.add_node(monitor)
    children: list[Child] = []
    start: Optional[float] = None

    def running() -> bool:
        return rclpy.ok() and not stop.requested.is_set()

    def spin(seconds: float) -> None:
        end = time.monotonic() + seconds
        while running() and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)

    try:
        recorder = None
        if not args.no_record:
            if os.path.exists(bag):
                raise SystemExit(f'{bag} exists; choose another --output')
            recorder = Child('record', record_command(bag), logs)
            children.append(recorder)
        live = None
        if args.live:
            live = Child('live_view',
                         live_command(names, args.host, args.port, args.sim_param), logs)
            children.append(live)
        robots = {n: Child(n, robot_command(n, args.strategy, args.robot_param), logs)
                  for n in names}
        children.extend(robots.values())
        sim = Child('sim_world', sim_command(names, args.targets, args.seed,
                                             args.real_time_factor, args.sim_param), logs)
        children.append(sim)
        print(f'sim_team: {args.robots} robots, {args.targets} targets, {args.strategy}, '
              f'seed {args.seed}, {args.duration:g} s sim time at {args.real_time_factor:g}x; '
              f'logs in {logs}', flush=True)
        if live is not None:
            line = wait_for_line(live, 'live_view: serving on ', 60.0)
            if line is None:
                raise RuntimeError('live_view did not start\n' + live.tail())
            result['live'] = line.split()[3]
            print(f"sim_team: live view on {result['live']} "
                  '(Foxglove app or web: Open connection -> Foxglove WebSocket)', flush=True)
        deadline = time.monotonic() + args.startup_timeout
        while running() and (monitor.clock is None or len(monitor.seen) < len(names)):
            spin(0.2)
            dead = [c.name for c in children if not c.alive()]
            if dead or time.monotonic() > deadline:
                missing = sorted(set(names) - monitor.seen)
                why = f'{dead} exited' if dead else f'no team/pose from {missing}'
                raise RuntimeError(f'start-up failed: {why}\n' +
                                   ''.join(f'--- {c.name}\n{c.tail()}' for c in children
                                           if c.name in dead or c.name in missing))
        if not running():
            raise RuntimeError('start-up interrupted')
        start = monitor.clock
        if start is None:                # rclpy shut down before the first /clock
            raise RuntimeError('start-up interrupted before the sim clock started')
        monitor.begin(start)
        print(f'sim_team: all {len(names)} robots up at sim t = {start:.1f} s', flush=True)
        last_print = start
        while running() and monitor.sim_time() < start + args.duration:
            spin(0.2)
            if not running():   # the stop signal reached the children too: they are leaving
                break
            if not sim.alive():
                time.sleep(1.0)     # a Ctrl-C that reached the sim first is ours too
                if not running():
                    break
                raise RuntimeError('sim_world exited\n' + sim.tail())
            for name, child in robots.items():
                if not child.alive() and name not in result['lost']:
                    result['lost'].append(name)
                    print(f'sim_team: {name} exited with {child.popen.returncode}\n'
                          f'{child.tail()}', flush=True)
            if monitor.sim_time() - last_print >= 10.0:
                last_print = monitor.sim_time()
                obs = monitor.observation_since(start)
                print(f'  t = {last_print - start:6.1f} s  Observation so far '
                      f'{obs if obs is not None else float("nan"):5.1f} %', flush=True)
        if not running():
            print('sim_team: interrupted: the Observation so far', flush=True)
        result['observation'] = monitor.observation_since(start)
        result['sim_observation'] = monitor.sim_observation
    finally:
        for child in children:           # recorder first, so the bag ends with the run
            child.stop()
        executor.shutdown()
        executor.remove_node(monitor)
        executor = None                  # dropped before the node: runtime/teardown.py says why
        teardown([monitor])
    if not args.no_record and os.path.isfile(os.path.join(bag, 'metadata.yaml')):
        result['bag'] = bag
        if not args.no_report:
            from region_tracking.tools.report import make_report
            result['report'], _ = make_report(bag, bag + '_report')
    return result


def main(argv: Optional[list[str]] = None) -> int:
    """Run the team, print the Observation; exit 1 if the run could not be made."""
    args = parse_args(sys.argv[1:] if argv is None else list(argv))
    try:
        result = run(args)
    except RuntimeError as error:
        print(f'[FATAL] sim_team: {error}', file=sys.stderr, flush=True)
        return finish(1, argv)
    obs, sim_obs = result['observation'], result['sim_observation']
    print(f'Observation: {obs:.1f} % over {args.duration:g} s '
          f'({args.robots} robots, {args.targets} targets, {args.strategy}, seed {args.seed})'
          if obs is not None else 'Observation: not measured (no samples)', flush=True)
    if sim_obs is not None:
        print(f"sim's running Observation since its start: {sim_obs:.1f} %")
    if result['bag']:
        print(f"bag: {result['bag']}")
    if result['report']:
        print(f"report: {result['report']}")
    print('result: ' + json.dumps(result), flush=True)
    return finish(0 if obs is not None else 1, argv)


if __name__ == '__main__':
    sys.exit(main())
