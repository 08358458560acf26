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
The simulated team as several computers on one radio (network namespaces, root needed).

    sudo python -m region_tracking.tools.host_team [--robots 3] [--duration 60]
        [--static-peers] [--no-multicast] [--limit 256kbit] [--team-profile]
        [--strategy NAME] [--robot-param NAME:=VALUE]... [--output DIR]

The sim world runs on a host of its own, each robot on its own (tools/hosts.py: own network
namespace, own /dev/shm, so DDS goes over UDP, ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET). Every
10 s it prints what each robot sent and received over the radio (bytes/s, discovery and
data apart; the sim's sensor stream to a robot is on a wire of its own and not counted).
``--no-multicast`` drops multicast on every link (discovery then needs ``--static-peers``),
``--limit`` rate-limits each robot's radio, ``--team-profile`` runs the robots with the
Fast DDS profile of tools/team_multicast_profile.py (team topics by multicast). It runs on its own
ROS_DOMAIN_ID (the caller's, default 0) in namespaces nothing else can reach; at the end, or
on Ctrl-C, every process is stopped and the namespaces are deleted. Logs go to DIR.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys
import tempfile
import time
from typing import Optional, Sequence

from region_tracking.core.strategy import DEFAULT as DEFAULT_STRATEGY
from region_tracking.runtime.team_participant import DEFAULT_LOCAL_DOMAIN
from region_tracking.tools import hosts as hostlib
from region_tracking.tools.processes import stop_process
from region_tracking.tools.sim_team import robot_command, robot_names, sim_command

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
#: "[INFO] [1766224860.123456789] [robot1.planner]: teammate /robot2 heard"
_STAMP = re.compile(r'^\[\w+\] \[(\d+\.\d+)\]')


class LoggedProcess:
    """A process of one host whose output goes to a log file that can be searched."""

    def __init__(self, name: str, host: hostlib.Host, argv: Sequence[str], env: dict,
                 log_path: str) -> None:
        self.name = name
        self.host = host
        self.log_path = log_path
        self.started = time.time()      # wall clock, as the log stamps
        with open(log_path, 'w', encoding='utf-8') as out:
            self.popen = host.popen(argv, env, cwd=ROOT, stdout=out, stderr=out)

    def alive(self) -> bool:
        """Return True while the process runs."""
        return self.popen.poll() is None

    def lines(self) -> list[str]:
        """Return the lines of the log so far."""
        try:
            with open(self.log_path, encoding='utf-8', errors='replace') as handle:
                return handle.read().splitlines()
        except OSError:
            return []

    def find(self, pattern: str, start: int = 0) -> Optional[tuple[int, float, str]]:
        """Return (index, wall time stamp or nan, line) of the first match at index >= start."""
        regex = re.compile(pattern)
        for index, line in enumerate(self.lines()):
            if index >= start and regex.search(line):
                stamp = _STAMP.match(line)
                return index, float(stamp.group(1)) if stamp else float('nan'), line
        return None

    def wait_for(self, pattern: str, timeout: float, start: int = 0) -> tuple[int, float, str]:
        """Wait for find(pattern, start); raise AssertionError with the log tail if none."""
        deadline = time.monotonic() + timeout
        while True:
            found = self.find(pattern, start)
            if found:
                return found
            if time.monotonic() > deadline or not self.alive():
                break
            time.sleep(0.2)
        found = self.find(pattern, start)
        if found:
            return found
        raise AssertionError(f'{self.name}: no line matching {pattern!r} within {timeout} s '
                             f'(exit {self.popen.poll()}); log tail:\n{self.tail()}')

    def tail(self, count: int = 30) -> str:
        """Return the last count lines of the log."""
        return '\n'.join(self.lines()[-count:])

    def stop(self, grace: float = 10.0) -> Optional[int]:
        """SIGINT, then SIGTERM, then SIGKILL; return the exit code."""
        return stop_process(self.popen, grace)


class HostTeam:
    """The sim world and the robots of a :class:`hosts.Hosts`, each on its own host."""

    def __init__(self, hosts: hostlib.Hosts, env: dict, log_dir: str,
                 static_peers: bool = False, robot_params: Sequence[str] = (),
                 strategy: str = DEFAULT_STRATEGY, team_profile: Optional[str] = None,
                 targets: int = 12, seed: int = 3, radio: bool = False,
                 local_domain: int = DEFAULT_LOCAL_DOMAIN) -> None:
        self.hosts = hosts
        self.env = env
        self.log_dir = log_dir
        self.static_peers = static_peers
        self.robot_params = list(robot_params)
        self.strategy = strategy
        self.team_profile = team_profile
        self.targets = targets
        self.seed = seed
        #: Radio mode: robots' own graphs on local_domain (with the sim, on its wire), the
        #: team on the caller's ROS_DOMAIN_ID through each robot's team_link.
        self.radio = radio
        self.local_domain = local_domain
        self.processes: dict[str, LoggedProcess] = {}
        self._starts: dict[str, int] = {}

    def host_environment(self, host: str) -> dict:
        """Return the environment of a tool on host's robot graph (the sim's, in radio mode)."""
        if self.radio:
            return self.hosts.local_environment(host, self.env, self.local_domain)
        return self.hosts.environment(host, self.env, self.static_peers)

    def _env(self, host: str, profile: bool) -> dict:
        if self.radio and host == 'sim':
            env = self.hosts.local_environment(host, self.env, self.local_domain)
        else:
            env = self.hosts.environment(host, self.env, self.static_peers,
                                         radio_only=self.radio,
                                         local_domain=self.local_domain if self.radio else None)
        if profile and self.team_profile and not self.radio:
            env['FASTRTPS_DEFAULT_PROFILES_FILE'] = self.team_profile
        else:
            env.pop('FASTRTPS_DEFAULT_PROFILES_FILE', None)
        return env

    def _start(self, name: str, host: str, args: list, profile: bool) -> LoggedProcess:
        count = self._starts.get(name, 0) + 1
        self._starts[name] = count
        log = os.path.join(self.log_dir, f'{name}.log' if count == 1 else f'{name}.{count}.log')
        proc = LoggedProcess(name, self.hosts[host], [sys.executable] + args,
                             self._env(host, profile), log)
        self.processes[name] = proc
        return proc

    def start_sim(self, extra: Sequence[str] = ()) -> LoggedProcess:
        """Start the sim world on the sim host, with a body for every robot."""
        return self._start('sim', 'sim', sim_command(self.hosts.robots, self.targets,
                                                     self.seed, 1.0, extra), profile=False)

    def start_robot(self, name: str, extra: Sequence[str] = ()) -> LoggedProcess:
        """Start robot name's process on its host."""
        args = robot_command(name, self.strategy, self.robot_params + list(extra))
        if self.radio:
            args[2:2] = ['--radio', '--local-domain', str(self.local_domain),
                         '--local-peers', self.hosts.wire_peers(name)]
        return self._start(name, name, args, profile=True)

    def start(self) -> None:
        """Start every robot, then the sim world."""
        for name in self.hosts.robots:
            self.start_robot(name)
        self.start_sim()

    def wait_heard(self, timeout: float, names: Optional[Sequence[str]] = None) -> None:
        """Wait until the planner of every robot of names has heard every other one."""
        names = list(names or self.hosts.robots)
        deadline = time.monotonic() + timeout
        for name in names:
            for other in names:
                if other != name:
                    self.processes[name].wait_for(f'teammate /{other} heard',
                                                  max(deadline - time.monotonic(), 1.0))

    def stop(self, name: str) -> Optional[int]:
        """Stop one process (SIGINT first); return its exit code."""
        return self.processes[name].stop()

    def stop_all(self, grace: float = 10.0) -> dict[str, Optional[int]]:
        """
        Stop every process at once: SIGINT, then SIGTERM, then SIGKILL; return exit codes.

        All of them get each signal together (one after the other, a team takes a grace
        period per process); those still running after grace s get the next one.
        """
        procs = list(self.processes.values())
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            running = [p for p in procs if p.alive()]
            if not running:
                break
            for proc in running:
                try:
                    proc.popen.send_signal(sig)
                except OSError:
                    pass
            deadline = time.monotonic() + grace
            while time.monotonic() < deadline and any(p.alive() for p in running):
                time.sleep(0.1)
        return {name: proc.popen.poll() for name, proc in self.processes.items()}


def rates(before: dict, after: dict, seconds: float) -> dict:
    """Return bytes/s per way and kind between two :meth:`Hosts.radio_counts` results."""
    return {way: {kind: (after[way][kind][0] - before[way][kind][0]) / seconds
                  for kind in after[way]}
            for way in after}


def parse_args(argv: list[str]) -> argparse.Namespace:
    """Parse the command line."""
    parser = argparse.ArgumentParser(prog='host_team',
                                     description=__doc__.strip().splitlines()[0])
    parser.add_argument('--robots', type=int, default=3, help='team size (1..20)')
    parser.add_argument('--duration', type=float, default=60.0,
                        help='wall seconds to run once every robot heard every other')
    parser.add_argument('--strategy', default=DEFAULT_STRATEGY)
    parser.add_argument('--static-peers', action='store_true',
                        help='ROS_STATIC_PEERS with every address a host can reach')
    parser.add_argument('--no-multicast', action='store_true',
                        help='drop multicast on every link (use with --static-peers)')
    parser.add_argument('--limit', default='', help="rate-limit each robot's radio (256kbit)")
    parser.add_argument('--team-profile', action='store_true',
                        help='team topics by multicast (tools/team_multicast_profile.py profile)')
    parser.add_argument('--radio', action='store_true',
                        help="radio mode: each robot's own graph (with the sim on its wire) "
                        'on --local-domain, the team through its team_link')
    parser.add_argument('--local-domain', type=int, default=DEFAULT_LOCAL_DOMAIN)
    parser.add_argument('--robot-param', action='append', default=[], metavar='NAME:=VALUE')
    parser.add_argument('--startup-timeout', type=float, default=120.0)
    parser.add_argument('--output', default='', help='log directory (default: a temporary one)')
    args = parser.parse_args(argv)
    if not 1 <= args.robots <= 20 or not args.duration > 0:
        parser.error('need 1 <= --robots <= 20 and --duration > 0')
    if args.limit:
        try:
            hostlib.parse_rate(args.limit)
        except ValueError as error:
            parser.error(str(error))
    return args


def main(argv: Optional[list[str]] = None) -> int:
    """Run the team across hosts, print the radio load; 1 if it could not be made."""
    args = parse_args(sys.argv[1:] if argv is None else list(argv))
    log_dir = os.path.abspath(args.output or tempfile.mkdtemp(prefix='host_team_'))
    os.makedirs(log_dir, exist_ok=True)
    env = dict(os.environ)
    env.setdefault('ROS_HOME', os.path.join(log_dir, 'ros_home'))
    env.setdefault('ROS_LOG_DIR', os.path.join(log_dir, 'ros_log'))
    env['PYTHONUNBUFFERED'] = '1'
    env['RCUTILS_COLORIZED_OUTPUT'] = '0'
    names = robot_names(args.robots)
    try:
        hosts = hostlib.Hosts(names, sim=True)
    except hostlib.HostsUnavailable as error:
        print(f'[FATAL] host_team: {error}', file=sys.stderr)
        return 1
    profile = None
    if args.team_profile:
        from region_tracking.tools.team_multicast_profile import write_profile
        profile = write_profile(os.path.join(log_dir, 'team_profile.xml'), names,
                                int(env.get('ROS_DOMAIN_ID', '0')))
    team = HostTeam(hosts, env, log_dir, static_peers=args.static_peers,
                    robot_params=args.robot_param, strategy=args.strategy,
                    team_profile=profile, radio=args.radio, local_domain=args.local_domain)
    try:
        if args.no_multicast:
            hosts.drop_multicast()
        if args.limit:
            hosts.limit(args.limit)
        team.start()
        print(f'host_team: {args.robots} robots on hosts {hosts.tag}-*; logs in {log_dir}',
              flush=True)
        team.wait_heard(args.startup_timeout)
        print('host_team: every robot heard every other', flush=True)
        end = time.monotonic() + args.duration
        while time.monotonic() < end:
            before = {n: hosts.radio_counts(n) for n in names}
            t0 = time.monotonic()
            time.sleep(min(10.0, max(end - time.monotonic(), 0.5)))
            seconds = time.monotonic() - t0
            for name in names:
                r = rates(before[name], hosts.radio_counts(name), seconds)
                print(f"  {name}: sent {sum(r['sent'].values()):8.0f} B/s (discovery "
                      f"{r['sent']['discovery']:.0f}, data {r['sent']['data']:.0f}), received "
                      f"{sum(r['received'].values()):8.0f} B/s", flush=True)
            dead = [n for n, p in team.processes.items() if not p.alive()]
            if dead:
                print(f'host_team: {dead} exited', flush=True)
                return 1
    except AssertionError as error:
        print(f'[FATAL] host_team: {error}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print('host_team: interrupted', flush=True)
    finally:
        team.stop_all()
        hosts.close()
    return 0


if __name__ == '__main__':
    sys.exit(main())
