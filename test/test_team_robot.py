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
driver runs against the RMP emulator on a pty, as a child process of its own (the default)
or in the robot process (``driver_process:=false``), its cmd_vel and odom then carried by
the same-process transport. A refused parameter stops it with exit code 2.
"""

import json
import re

import pytest
from region_tracking.nodes.robot import ros_arguments
from region_tracking.tools.sim_team import robot_command, sim_command
import rmw_kits

pytestmark = [pytest.mark.ros, pytest.mark.both_rmws]

TOPIC = 'region_tracking.tools.topic'


def test_ros_arguments():
    argv = ['robot', '--with-driver', '--ros-args', '-r', '__ns:=/r1', '-p', 'a:=1', '--',
            'x', '--ros-args', '-p', 'b:=2']
    assert ros_arguments(argv) == ['-r', '__ns:=/r1', '-p', 'a:=1', '-p', 'b:=2']


def transport_mode(rmw: str) -> str:
    """Return the robot's log line of its same-process transport on rmw."""
    mode = 'in-process' if rmw == rmw_kits.FASTDDS else 'pass-through'
    return f'same-process transport: {mode}'


def test_robot_runs_the_team_nodes_on_sim(ros_env, rmw):
    ros_env.start(sim_command(['robot1'], 4, 1, 1.0), name='sim')
    robot = ros_env.start(robot_command('robot1', 'cog_following', ['peer_timeout:=4.5']),
                          name='robot1')
    robot.wait_for(r'robot /robot1 running localizer, tracker_adapter, planner, navigator',
                   timeout=90)
    wanted = ['/robot1/robot', '/robot1/localizer', '/robot1/tracker_adapter',
              '/robot1/planner', '/robot1/navigator']
    names = ros_env.list_graph(['--nodes'], lambda lines: set(wanted) <= set(lines))
    assert set(wanted) <= set(names), names
    # One /clock subscription in the process, on its hidden hub
    # (runtime/clock_subscription.py).
    hub = '/robot1/_sim_clock'
    readers = ros_env.list_graph(['--subscribers', '/clock'], lambda lines: hub in lines)
    assert [ln for ln in readers if ln.startswith('/robot1/')] == [hub], readers
    # -p reached the planner; its own config file gave it the rest.
    robot.wait_for(r'planner of /robot1: strategy cog_following', timeout=30)
    for topic, kind in (('/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped'),
                        ('/robot1/cmd_vel', 'geometry_msgs/msg/Twist'),
                        ('/robot1/team/pose', 'geometry_msgs/msg/PoseWithCovarianceStamped')):
        echo = ros_env.start_module(TOPIC, 'echo', topic, kind, '--count', '2', '--reliable')
        assert echo.wait_exit(timeout=90) == 0, echo.output + robot.output[-3000:]
        msg = json.loads([ln for ln in echo.lines if ln.startswith('{')][0])
        if 'header' in msg:
            assert msg['header']['frame_id'] == 'map'
    robot.stop()
    assert robot.popen.returncode == 0, robot.output[-3000:]
    assert 'Traceback' not in robot.output, robot.output[-3000:]
    # On Fast DDS its endpoints skip each other (runtime/local_endpoints.py) and its nodes'
    # pairs all go through the same-process transport (else: exit code 2, above).
    assert transport_mode(rmw) in robot.output, robot.output[-3000:]


@pytest.mark.parametrize('driver_process', ['true', 'false'])
def test_robot_with_driver_on_emulated_rmp(ros_env, rmw, driver_process):
    emulator = ros_env.start_module('region_tracking.tools.rmp_emulator', '--interface',
                                    'serial', name='emulator')
    tty = emulator.wait_for(r'ready on serial (\S+)', timeout=60).group(1)
    robot = ros_env.start_module('region_tracking.nodes.robot', '--with-driver', '--ros-args',
                                 '-r', '__ns:=/robot1', '-p', f'port:={tty}',
                                 '-p', f'driver_process:={driver_process}', name='robot1')
    robot.wait_for(r'robot /robot1 running rmp_driver, localizer, tracker_adapter, planner, '
                   r'navigator', timeout=90)
    wanted = {'/robot1/rmp_driver', '/robot1/planner'}
    names = ros_env.list_graph(['--nodes'], lambda lines: wanted <= set(lines))
    assert wanted <= set(names), names
    echo = ros_env.start_module(TOPIC, 'echo', '/robot1/odom', 'nav_msgs/msg/Odometry',
                                '--count', '3')
    assert echo.wait_exit(timeout=90) == 0, echo.output + robot.output[-3000:]
    # In-process the driver's odom and cmd_vel pairs go through the transport (else exit 2).
    assert transport_mode(rmw) in robot.output, robot.output[-3000:]
    robot.stop()
    assert robot.popen.returncode == 0, robot.output[-3000:]
    assert 'Traceback' not in robot.output, robot.output[-3000:]


def test_robot_refuses_a_bad_parameter(ros_env):
    robot = ros_env.start_module('region_tracking.nodes.robot', '--ros-args', '-r',
                                 '__ns:=/robot1', '-p', 'strategy:=teleport', name='robot1')
    assert robot.wait_exit(timeout=90) == 2, robot.output
    assert re.search(r'\[FATAL\].*strategy', robot.output), robot.output
