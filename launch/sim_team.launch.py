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
The simulated team on a machine with a full ROS 2 install: sim world plus N robots.

    ros2 launch region_tracking sim_team.launch.py robots:=3 targets:=12 strategy:=global_max

Mirrors `ros2 run region_tracking sim_team` (which also records, stops after a duration and
prints the Observation), with the same start poses: the sim world publishes /clock and every
robot (robot1..robotN, robot.launch.py without the driver) runs on sim time. The arguments are
checked before anything starts (a bad one starts nothing); when sim_world exits, the whole
launch shuts down. Record with
`ros2 run region_tracking record -o team_bag --ros-args -p use_sim_time:=true`.
"""

import os

from launch import LaunchDescription
from launch.actions import (DeclareLaunchArgument, IncludeLaunchDescription, OpaqueFunction,
                            Shutdown, TimerAction)
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare
from region_tracking.core.planner import STRATEGIES
from region_tracking.tools.sim_team import robot_names, start_poses

PACKAGE = 'region_tracking'


#: s from a clean exit of the sim world to the team's shutdown, if no Ctrl-C came meanwhile.
WORLD_GONE_GRACE_S = 5.0


def sim_world_exited(event, context):
    """
    Shut the team down once the sim world is gone, but never signal a stopping team again.

    A world that failed (exit code not 0) shuts the team down at once. A clean exit is a stop
    signal: after a Ctrl-C (SIGINT to the process group, as a terminal sends) every node has
    its own, and a shutdown now would signal nodes that are exiting; launch signals through
    Popen.send_signal, which polls first and so reaps a node that has just exited, and
    asyncio's child watcher then reports it "process has died" with exit code 255 (CI,
    2026-12-24; launch may see the world's exit before its own SIGINT). So a clean exit shuts
    the team down WORLD_GONE_GRACE_S later, and only if the launch is not shutting down by
    then (a world stopped on its own).
    """
    if context.is_shutdown:
        return None
    if event.returncode != 0:
        return [Shutdown(reason=f'sim_world exited with code {event.returncode}')]
    return [TimerAction(period=WORLD_GONE_GRACE_S,
                        actions=[OpaqueFunction(function=_shutdown_unless_stopping)])]


def _shutdown_unless_stopping(context):
    if context.is_shutdown:
        return None
    return [Shutdown(reason='sim_world exited')]


def _whole(context, name, low, high):
    """Return launch argument name as an int in [low, high]; raise with the reason if not."""
    text = LaunchConfiguration(name).perform(context)
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or not low <= value <= high:
        raise ValueError(f'{name}:={text} must be a whole number in [{low}, {high}]')
    return value


def _team(context):
    """Check the arguments, then start the sim world and robot1..robotN on sim time."""
    count = _whole(context, 'robots', 1, 100)
    targets = _whole(context, 'targets', 0, 10000)
    seed = _whole(context, 'seed', 0, 2 ** 31 - 1)
    rate = LaunchConfiguration('real_time_factor').perform(context)
    try:
        rate_value = float(rate)
    except ValueError:
        rate_value = float('nan')
    if not 0.1 <= rate_value <= 100.0:
        raise ValueError(f'real_time_factor:={rate} must be a number in [0.1, 100]')
    strategy = LaunchConfiguration('strategy').perform(context)
    if strategy and strategy not in STRATEGIES:
        raise ValueError(f"strategy:={strategy} is not one of {', '.join(STRATEGIES)}")
    names = robot_names(count)
    world = Node(package=PACKAGE, executable='sim_world', name='sim_world', output='screen',
                 parameters=[PathJoinSubstitution([FindPackageShare(PACKAGE), 'config',
                                                   'sim_world.yaml']),
                             {'publish_clock': True, 'frame_prefix': True, 'robot_names': names,
                              'robot_poses': start_poses(count), 'num_targets': targets,
                              'seed': seed, 'real_time_factor': rate_value}],
                 on_exit=sim_world_exited)
    robot_launch = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'robot.launch.py')
    robots = [IncludeLaunchDescription(
        PythonLaunchDescriptionSource(robot_launch),
        launch_arguments={'namespace': name, 'use_sim_time': 'true', 'with_driver': 'false',
                          'strategy': strategy}.items())
              for name in names]
    return [world] + robots


def generate_launch_description():
    """Declare the arguments; the sim world and the robots start once they are checked."""
    return LaunchDescription([
        # launch's own argument: seconds from Ctrl-C (SIGINT) to SIGTERM; its default of 5 s
        # is too short for a team cleaning up at once on a loaded 2-core machine
        DeclareLaunchArgument('sigterm_timeout', default_value='20',
                              description='s a node has to exit after SIGINT before SIGTERM'),
        DeclareLaunchArgument('robots', default_value='3', description='team size N (1-100)'),
        DeclareLaunchArgument('targets', default_value='12', description='targets at start'),
        DeclareLaunchArgument('seed', default_value='1', description='sim random seed'),
        DeclareLaunchArgument('real_time_factor', default_value='1.0',
                              description='simulated seconds per wall second'),
        DeclareLaunchArgument('strategy', default_value='',
                              description='planner strategy (' + ' | '.join(STRATEGIES)
                              + "); '' keeps config/planner.yaml's"),
        OpaqueFunction(function=_team),
    ])
