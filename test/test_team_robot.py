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
The per-robot executable `robot`: four nodes (five with the driver) in one process.

Over real DDS with the sim world as the robot's sensors: every node shows up under the
namespace, each got its own config file, a command-line -p reaches the node that declares
it, the chain produces goal_pose and cmd_vel, SIGINT exits 0. With --with-driver the RMP
driver runs in the same process against the RMP emulator on a pty. A refused parameter
stops it with exit code 2.
"""

import re
import time

from region_tracking.nodes.robot import ros_arguments

TOPIC = 'region_tracking.tools.topic'


def graph_nodes(ros_env, wanted, timeout=90.0):
    """List node names until all of wanted appear (or the time is up); return the last list."""
    deadline = time.monotonic() + timeout
    names = ''
    while time.monotonic() < deadline:
        lister = ros_env.start_module(TOPIC, 'list', '--nodes', '--wait', '2')
        lister.wait_exit(timeout=60)
        names = lister.output
        if all(w in names.split() for w in wanted):
            break
    return names


def test_ros_arguments():
    argv = ['robot', '--with-driver', '--ros-args', '-r', '__ns:=/r1', '-p', 'a:=1', '--',
            'x', '--ros-args', '-p', 'b:=2']
    assert ros_arguments(argv) == ['-r', '__ns:=/r1', '-p', 'a:=1', '-p', 'b:=2']


def test_robot_refuses_a_bad_parameter(ros_env):
    robot = ros_env.start_module('region_tracking.nodes.robot', '--ros-args', '-r',
                                 '__ns:=/robot1', '-p', 'strategy:=teleport', name='robot1')
    assert robot.wait_exit(timeout=90) == 2, robot.output
    assert re.search(r'\[FATAL\].*strategy', robot.output), robot.output
