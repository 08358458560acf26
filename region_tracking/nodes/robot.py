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
One robot in one process: localizer, tracker_adapter, planner and navigator (+ rmp_driver).

    python -m region_tracking.nodes.robot [--with-driver] --ros-args -r __ns:=/robot1 \
        [-p use_sim_time:=true] [--params-file team_member.yaml] [-p strategy:=cog_following]

Every node gets its defaults from <config_dir>/<executable>.yaml (the package's config/
unless the `config_dir` parameter says otherwise) as node-local arguments, then the command
line's --ros-args on top, so `/**` keys of one node's file never leak into another node of
the same process. A `-p name:=value` on the command line reaches every node that declares
that parameter. The team nodes share one executor (nodes/runtime.py spin_nodes), hand
odometry/filtered, team/pose, team/targets and goal_pose to each other in-process
(nodes/in_process.py) and, on sim time, share one /clock subscription
(nodes/sim_clock.py); the RMP driver, when there, runs as a child process of its own
(`driver_process`, :class:`DriverProcess`), so a long plan never delays its keep-alive,
odometry or services.
"""

from __future__ import annotations

import argparse
import ctypes
import ctypes.util
from dataclasses import dataclass
import importlib
import os
import signal
import subprocess
import sys
from typing import Optional

import rclpy
from rclpy.node import Node

from region_tracking.core.params import param
from region_tracking.nodes import local_endpoints, runtime
from region_tracking.nodes.guard import GuardedNode
from region_tracking.nodes.parameters import (add_combination_check, declare_parameters,
                                              param_specs, ParameterError, validate_config)
from region_tracking.nodes.sim_clock import share_sim_clock
from region_tracking.runtime import team_participant

#: (executable = config file stem, module, class) of the nodes every robot runs, in order.
TEAM_NODES = (
    ('localizer', 'region_tracking.nodes.localizer_node', 'LocalizerNode'),
    ('tracker_adapter', 'region_tracking.nodes.tracker_adapter_node', 'TrackerAdapterNode'),
    ('planner', 'region_tracking.nodes.planner_node', 'PlannerNode'),
    ('navigator', 'region_tracking.nodes.navigator_node', 'NavigatorNode'),
)
#: The Segway RMP driver, for real robots only.
DRIVER_NODE = ('rmp_driver', 'region_tracking.nodes.rmp_driver_node', 'RmpDriverNode')

TEAM_NAMES = [exe for exe, _, _ in TEAM_NODES]
#: prctl(2) option: the signal a child gets when its parent dies.
PR_SET_PDEATHSIG = 1


def _team_subset(value) -> Optional[str]:
    items = list(value) if not isinstance(value, str) else None
    if items is None or not items or not set(items) <= set(TEAM_NAMES) or \
            len(set(items)) != len(items):
        return f'must be a non-empty list without repeats from {TEAM_NAMES}, got {value!r}'
    return None


@dataclass
class RobotConfig:
    """The robot process's own parameters (each team node has its own config)."""

    with_driver: bool = param(False, 'Also run the Segway RMP driver (real robot), see '
                              'driver_process.', read_only=True)
    nodes: list = param(list(TEAM_NAMES), 'Team nodes to run here (e.g. without navigator '
                        'when Nav2 drives the robot from goal_pose); a non-empty list without '
                        'repeats of these.', read_only=True)
    config_dir: str = param('', "Directory of the per-node defaults <executable>.yaml; '' = "
                            "the package's config/ directory.", read_only=True)
    driver_process: bool = param(True, 'With the driver: run it as a child process of its own '
                                 "(the rmp_driver executable with this process's ROS "
                                 'arguments), so planning never delays its keep-alive, '
                                 'odometry and services; false: in this process, on the '
                                 'executor of every node.', read_only=True)

    def validate(self) -> None:
        """Raise ValueError unless nodes is a non-empty subset of the team nodes."""
        reason = _team_subset(self.nodes)
        if reason:
            raise ValueError(f"parameter 'nodes' {reason}")


PARAMS = param_specs(RobotConfig)


def default_config_dir() -> str:
    """Return the installed share/region_tracking/config, else the source tree's config/."""
    try:
        from ament_index_python.packages import get_package_share_directory
        share = os.path.join(get_package_share_directory('region_tracking'), 'config')
        if os.path.isdir(share):
            return share
    except (ImportError, LookupError, OSError, ValueError):
        pass
    return os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))), 'config')


def ros_arguments(argv: list[str]) -> list[str]:
    """Return the tokens of every --ros-args section of argv (without the markers)."""
    tokens, inside = [], False
    for token in argv:
        if token == '--ros-args':
            inside = True
        elif token == '--' and inside:
            inside = False
        elif inside:
            tokens.append(token)
    return tokens


class RobotNode(GuardedNode):
    """The robot's own small node: holds the robot-level parameters of this process."""

    def __init__(self, **kwargs) -> None:
        super().__init__('robot', **kwargs)
        self.params = declare_parameters(self, PARAMS)
        add_combination_check(self, self.params, validate_config(RobotConfig))


def build_nodes(robot: RobotNode, with_driver: bool, user_ros_args: list[str]) -> list[Node]:
    """Construct the robot's team nodes (and driver); each reads its own config file first."""
    config_dir = robot.params['config_dir'] or default_config_dir()
    chosen = set(robot.params['nodes'])
    specs = ((DRIVER_NODE,) if with_driver else ()) + tuple(
        spec for spec in TEAM_NODES if spec[0] in chosen)
    nodes: list[Node] = []
    try:
        for exe, module, class_name in specs:
            cls = getattr(importlib.import_module(module), class_name)
            cli = ['--ros-args']
            path = os.path.join(config_dir, exe + '.yaml')
            if os.path.isfile(path):
                cli += ['--params-file', path]
            else:
                robot.get_logger().warning(f'no {path}: {exe} starts with its built-in defaults')
            cli += user_ros_args
            nodes.append(cls(cli_args=cli))
    except BaseException:
        for node in nodes:
            node.destroy_node()
        raise
    return nodes


def main(args: Optional[list[str]] = None) -> int:
    """Run the robot's nodes on one executor until SIGINT/SIGTERM."""
    argv = sys.argv if args is None else ['robot'] + list(args)
    parser = argparse.ArgumentParser(prog='robot', description=__doc__.strip().splitlines()[0])
    parser.add_argument('--with-driver', action='store_true',
                        help='also run the Segway RMP driver (or -p with_driver:=true)')
    parser.add_argument('--radio', action='store_true',
                        help="radio mode: this robot's own graph on --local-domain, on this "
                        'computer (and --local-peers) only; the team, on ROS_DOMAIN_ID, '
                        'through the team_link node (docs/deployment.md)')
    parser.add_argument('--local-domain', type=int,
                        default=team_participant.DEFAULT_LOCAL_DOMAIN,
                        help="radio mode: the domain of this robot's own graph")
    parser.add_argument('--local-peers', default='',
                        help="radio mode: static peers of this robot's own graph (its other "
                        "computers), ';'-separated")
    options = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    matching = local_endpoints.reason_to_match(ros_arguments(argv))
    try:
        radio = (team_participant.RadioProcess(options.local_domain, options.local_peers)
                 if options.radio else None)
    except ValueError as error:
        print(f'[FATAL] robot --radio: {error}', file=sys.stderr)
        return 2
    profile = radio_profile(radio, matching is None) if radio is not None else (
        local_endpoints.enable() if matching is None else None)
    if radio is not None:
        with radio.local_environment():
            stop = runtime.init(argv)
    else:
        stop = runtime.init(argv)
    nodes: list[Node] = []
    driver = None
    link = None
    team = None
    try:
        if radio is not None:   # first: it discovers the team while the rest is built
            team = radio.open_team(team_participant.namespace_of(ros_arguments(argv)),
                                   GuardedNode)
        robot = RobotNode()     # the first node of its own graph: that DDS participant
        local_endpoints.settle(profile)
        nodes.append(robot)
        if team is not None:
            link = make_link(robot, team, ros_arguments(argv))
        with_driver = options.with_driver or bool(robot.params['with_driver'])
        in_process = with_driver and not robot.params['driver_process']
        if with_driver and not in_process:
            driver = DriverProcess.start(robot.params['config_dir'] or default_config_dir(),
                                         ros_arguments(argv), robot.get_logger(),
                                         radio.child_environment() if radio else None)
        nodes += build_nodes(robot, in_process, ros_arguments(argv))
        hub = share_sim_clock(nodes)
        if hub is not None:
            nodes.append(hub)
        if link is not None:
            link.start_local()
            nodes += link.nodes()
    except ParameterError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        _stop_all(nodes, driver, team)
        return 2
    except BaseException:
        _stop_all(nodes, driver, team)
        raise
    names = (['rmp_driver'] if driver is not None else []) + [
        n.get_name() for n in nodes[1:] if n is not hub and n.context is robot.context]
    if matching is not None:
        robot.get_logger().info(f'DDS endpoints of this process match each other ({matching})')
    else:
        local = [n for n in nodes if n.context is robot.context]
        for pair in local_endpoints.unshared_local_pairs(local):
            robot.get_logger().error(
                f'{pair} is published in this process but not handed in-process, and this '
                f"process's DDS endpoints do not match: it gets nothing from here; run with "
                f'{local_endpoints.OFF_ENV}=1')
    robot.get_logger().info(f'robot {robot.get_namespace()} running ' + ', '.join(names))
    if driver is not None:
        robot.create_timer(1.0, driver.check)
    try:
        # Slices: its loop's own Python runs 5 times a second, not once per message (docs/
        # runtime.md). The single-node processes that `ros2 launch` runs keep spin_once.
        runtime.spin_nodes(nodes, stop, slices=True)
    finally:
        if driver is not None:
            driver.stop()
        if team is not None:
            team.close()
    return runtime.finish(0, args, stop)


def _stop_all(nodes: list[Node], driver: Optional['DriverProcess'],
              team: Optional[team_participant.TeamParticipant] = None) -> None:
    """Undo a start that failed half-way: the driver process, the nodes, the contexts."""
    if driver is not None:
        driver.stop()
    if team is not None and team.node not in nodes:
        nodes = nodes + [team.node]
    runtime.teardown(nodes)
    if team is not None:
        team.close()


def radio_profile(radio: team_participant.RadioProcess,
                  ignore_local_endpoints: bool) -> Optional[str]:
    """Write radio mode's Fast DDS profile for the process, if it is ours to write; its path."""
    xml = radio.fastdds_profile_xml(ignore_local_endpoints)
    if xml is None:
        return None
    path = local_endpoints.enable(xml, f'radio-{radio.team.domain}-'
                                       f'{int(ignore_local_endpoints)}{int(radio.team.multicast)}')
    radio.note_profile()
    return path


def make_link(robot: RobotNode, team: team_participant.TeamParticipant,
              user_ros_args: list[str]):
    """Return the team_link node (config/team_link.yaml, then the user's arguments)."""
    from region_tracking.nodes.team_link_node import TeamLinkNode
    cli = ['--ros-args']
    path = os.path.join(robot.params['config_dir'] or default_config_dir(), 'team_link.yaml')
    if os.path.isfile(path):
        cli += ['--params-file', path]
    return TeamLinkNode(team, cli_args=cli + user_ros_args)


class DriverProcess:
    """
    The RMP driver as a child process of the robot: its own interpreter, GIL and executor.

    Started as ``python -m region_tracking.nodes.rmp_driver_node`` with the driver's config
    file and this process's ROS arguments (so its namespace, remaps and ``-p`` values are
    the robot's). Planning in the robot process can then never delay its keep-alive,
    odometry or services. It gets SIGTERM if the robot process dies (``PR_SET_PDEATHSIG``),
    and a SIGINT when the robot stops; the driver commands zero from its first stop signal.
    """

    def __init__(self, popen: subprocess.Popen, logger) -> None:
        self.popen = popen
        self.logger = logger
        self._reported = False

    @classmethod
    def start(cls, config_dir: str, user_ros_args: list[str], logger,
              env: Optional[dict] = None) -> 'DriverProcess':
        """Start the driver process with its config file and the user's ROS arguments."""
        command = [sys.executable, '-m', DRIVER_NODE[1], '--ros-args']
        path = os.path.join(config_dir, DRIVER_NODE[0] + '.yaml')
        if os.path.isfile(path):
            command += ['--params-file', path]
        popen = subprocess.Popen(command + user_ros_args, preexec_fn=_end_with_parent, env=env)
        return cls(popen, logger)

    def check(self) -> None:
        """Log (once) that the driver process ended while the robot runs."""
        code = self.popen.poll()
        if code is not None and not self._reported and not runtime.STOPPING.is_set():
            self._reported = True
            self.logger.error(f'the rmp_driver process (pid {self.popen.pid}) exited with '
                              f'code {code}: this robot has no driver now')

    def stop(self, timeout: float = runtime.STOP_EXIT_AFTER + 2.0) -> Optional[int]:
        """Send the driver process SIGINT and wait for its end (SIGKILL after timeout s)."""
        if self.popen.poll() is None:
            self.popen.send_signal(signal.SIGINT)
            try:
                self.popen.wait(timeout)
            except subprocess.TimeoutExpired:
                self.logger.error(f'the rmp_driver process (pid {self.popen.pid}) did not '
                                  f'stop in {timeout:.0f} s: killed')
                self.popen.kill()
                self.popen.wait()
        return self.popen.returncode


def _end_with_parent() -> None:
    """In the child before exec: get SIGTERM when the parent (the robot process) dies."""
    libc = ctypes.CDLL(ctypes.util.find_library('c'), use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


if __name__ == '__main__':
    sys.exit(main())
