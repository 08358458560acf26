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
that parameter. The team nodes share one executor (nodes/common.py spin_nodes); the RMP
driver, when there, spins on an executor of its own in a second thread (`driver_thread`),
so a long plan never delays its odometry; its keep-alive commands go out from a thread of
their own (drivers/keepalive.py) whatever the executors are doing.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
import importlib
import os
import sys
import threading
from typing import Optional

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from region_tracking.core.params import param
from region_tracking.drivers.keepalive import raise_thread_priority
from region_tracking.nodes.common import (add_combination_check, declare_parameters,
                                          param_specs, ParameterError, spin_nodes,
                                          stopped_while_starting, validate_config)
from region_tracking.nodes.guard import GuardedNode
from region_tracking.nodes.lean_executor import LeanExecutor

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


def _team_subset(value) -> Optional[str]:
    items = list(value) if not isinstance(value, str) else None
    if items is None or not items or not set(items) <= set(TEAM_NAMES) or \
            len(set(items)) != len(items):
        return f'must be a non-empty list without repeats from {TEAM_NAMES}, got {value!r}'
    return None


@dataclass
class RobotConfig:
    """The robot process's own parameters (each team node has its own config)."""

    with_driver: bool = param(False, 'Also run the Segway RMP driver in this process (real '
                              'robot).', read_only=True)
    nodes: list = param(list(TEAM_NAMES), 'Team nodes to run here (e.g. without navigator '
                        'when Nav2 drives the robot from goal_pose); a non-empty list without '
                        'repeats of these.', read_only=True)
    config_dir: str = param('', "Directory of the per-node defaults <executable>.yaml; '' = "
                            "the package's config/ directory.", read_only=True)
    driver_thread: bool = param(True, 'With the driver: spin it on its own executor thread, '
                                'so planning never delays its odometry and services (false: '
                                'one executor for every node; the keep-alive has a thread of '
                                'its own either way).', read_only=True)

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
    options = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    robot = None
    try:
        robot = RobotNode()
        with_driver = options.with_driver or bool(robot.params['with_driver'])
        nodes = build_nodes(robot, with_driver, ros_arguments(argv))
    except ParameterError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        if robot is not None:
            robot.destroy_node()
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:  # Ctrl-C while the nodes were being built
        return stopped_while_starting()
    robot.get_logger().info(
        f'robot {robot.get_namespace()} running ' + ', '.join(n.get_name() for n in nodes))
    driver = None
    if with_driver and robot.params['driver_thread']:
        driver, nodes = nodes[0], nodes[1:]      # DRIVER_NODE is built first
        executor, thread = spin_in_thread(driver)
    try:
        spin_nodes([robot] + nodes)
    finally:
        if driver is not None:
            executor.shutdown(timeout_sec=2.0)
            thread.join(timeout=5.0)
            driver.destroy_node()
    return 0


#: Nice value asked for the driver thread (refused without the privilege: then it stays 0).
#: The interpreter's switch interval is already short: the driver's keep-alive thread
#: (drivers/keepalive.py) shortened it when the driver node was built.
DRIVER_NICE = -10


def spin_in_thread(node: Node) -> tuple:
    """Spin node on its own LeanExecutor in a daemon thread; return (executor, thread)."""
    executor = LeanExecutor()
    executor.add_node(node)

    def run() -> None:
        raise_thread_priority(None, DRIVER_NICE)
        try:
            executor.spin()
        except ExternalShutdownException:
            pass
        except RuntimeError:
            if rclpy.ok():       # a context shut down by SIGINT/SIGTERM is a normal stop
                raise

    thread = threading.Thread(target=run, name=node.get_name(), daemon=True)
    thread.start()
    return executor, thread


if __name__ == '__main__':
    sys.exit(main())
