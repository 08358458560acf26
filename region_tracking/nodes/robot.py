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
that parameter. The team nodes share one executor (runtime/spin.py), are built with the
process's same-process transport (runtime/same_process.py: in-process delivery where the
process's own DDS endpoints do not match, runtime/local_endpoints.py; a pair it cannot
carry stops the process with exit code 2) and, on sim time, share one /clock subscription
(runtime/clock_subscription.py); the RMP driver, when there, runs as a child process of its
own (`driver_process`, :class:`DriverProcess`), so a long plan never delays its keep-alive,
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
from rclpy.utilities import get_rmw_implementation_identifier

from region_tracking.core.params import param
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, declare_parameters, param_specs,
                                            ParameterError, validate_config)
from region_tracking.runtime import local_endpoints, team_participant
from region_tracking.runtime.clock_subscription import share_sim_clock
from region_tracking.runtime.exit import finish
from region_tracking.runtime.same_process import SameProcessTransport
from region_tracking.runtime.spin import spin_nodes
from region_tracking.runtime.stop import init, STOP_EXIT_AFTER, STOPPING
from region_tracking.runtime.teardown import teardown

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


def build_nodes(robot: RobotNode, with_driver: bool, user_ros_args: list[str],
                transport: Optional[SameProcessTransport] = None) -> list[Node]:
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
            nodes.append(cls(cli_args=cli, same_process=transport))
    except BaseException:
        for node in nodes:
            node.destroy_node()
        raise
    return nodes


def make_transport(robot: RobotNode) -> SameProcessTransport:
    """Return the process's transport: in-process only where its own endpoints do not match."""
    rmw = get_rmw_implementation_identifier()
    in_process = rmw == 'rmw_fastrtps_cpp' and not local_endpoints.endpoints_match(robot)
    return SameProcessTransport(in_process)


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
    team_participant.add_local_arguments(parser, 'radio mode: ')
    options = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    try:
        radio = (team_participant.RadioProcess(options.local_domain, options.local_peers)
                 if options.radio else None)
    except ValueError as error:
        print(f'[FATAL] robot --radio: {error}', file=sys.stderr)
        return 2
    if radio is not None:
        with radio.local_environment():
            stop = init(argv)
    else:
        stop = init(argv)
    not_asked = local_endpoints.reason_not_to_ask(get_rmw_implementation_identifier())
    nodes: list[Node] = []
    driver = None
    team = None
    try:
        with team_participant.first_participants(radio, not_asked):
            if radio is not None:   # first: it discovers the team while the rest is built
                from region_tracking.nodes.team_link_node import TeamEndpoints
                team = radio.open_team(team_participant.namespace_of(ros_arguments(argv)),
                                       GuardedNode, TeamEndpoints)
            robot = RobotNode()     # the first node of its own graph: its DDS participant
        nodes.append(robot)
        transport = make_transport(robot)
        with_driver = options.with_driver or bool(robot.params['with_driver'])
        in_process_driver = with_driver and not robot.params['driver_process']
        if with_driver and not in_process_driver:
            driver = DriverProcess.start(robot.params['config_dir'] or default_config_dir(),
                                         ros_arguments(argv), robot.get_logger(),
                                         radio.child_environment() if radio else None)
        nodes += build_nodes(robot, in_process_driver, ros_arguments(argv), transport)
        hub = share_sim_clock(nodes)
        if hub is not None:
            nodes.append(hub)
        if team is not None:
            nodes += make_link(robot, team, ros_arguments(argv), transport).nodes()
    except ParameterError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        _stop_all(nodes, driver, team)
        return 2
    except BaseException:
        _stop_all(nodes, driver, team)
        raise
    if transport.refuse_unshared(nodes, robot.get_logger()):
        _stop_all(nodes, driver, team)
        return 2
    names = (['rmp_driver'] if driver is not None else []) + [
        n.get_name() for n in nodes[1:] if n is not hub and n.context is robot.context]
    if transport.in_process:
        robot.get_logger().info('same-process transport: in-process (the DDS endpoints of '
                                'this process do not match each other)')
    else:
        robot.get_logger().info('same-process transport: pass-through, DDS delivers (this '
                                "process's endpoints match each other; "
                                f'{not_asked or "Fast DDS ignored the property"})')
    robot.get_logger().info(f'robot {robot.get_namespace()} running ' + ', '.join(names))
    if driver is not None:
        robot.create_timer(1.0, driver.check)
    try:
        # Slices: its loop's own Python runs 5 times a second, not once per message (docs/
        # runtime.md). The single-node processes that `ros2 launch` runs keep spin_once.
        spin_nodes(nodes, stop, slices=True, transport=transport)
    finally:
        if driver is not None:
            driver.stop()
        if team is not None:
            team.close()
    return finish(2 if transport.refused else 0, args, stop)


def _stop_all(nodes: list[Node], driver: Optional['DriverProcess'],
              team: Optional[team_participant.TeamParticipant] = None) -> None:
    """Undo a start that failed half-way: the driver process, the nodes, the contexts."""
    if driver is not None:
        driver.stop()
    if team is not None and team.node not in nodes:
        nodes = nodes + [team.node]
    teardown(nodes)
    if team is not None:
        team.close()


def make_link(robot: RobotNode, team: team_participant.TeamParticipant,
              user_ros_args: list[str], transport: SameProcessTransport):
    """Return the team_link node (config/team_link.yaml, then the user's arguments)."""
    from region_tracking.nodes.team_link_node import TeamLinkNode
    cli = ['--ros-args']
    path = os.path.join(robot.params['config_dir'] or default_config_dir(), 'team_link.yaml')
    if os.path.isfile(path):
        cli += ['--params-file', path]
    return TeamLinkNode(team, cli_args=cli + user_ros_args, same_process=transport)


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
        if code is not None and not self._reported and not STOPPING.is_set():
            self._reported = True
            self.logger.error(f'the rmp_driver process (pid {self.popen.pid}) exited with '
                              f'code {code}: this robot has no driver now')

    def stop(self, timeout: float = STOP_EXIT_AFTER - 3.0) -> Optional[int]:
        """
        Send the driver process SIGINT and wait for its end (SIGKILL after timeout s).

        The default wait ends before this process's own stop deadline (runtime/stop.py), so
        a driver that hangs is killed rather than outliving a robot ended with code 124.
        """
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
