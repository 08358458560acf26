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
prints the Observation): the sim world publishes /clock and every robot (robot1..robotN,
robot.launch.py without the driver) runs on sim time. Record with
`ros2 run region_tracking record -o team_bag --ros-args -p use_sim_time:=true`.
"""

import os

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription, OpaqueFunction
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

PACKAGE = 'region_tracking'


def _robots(context):
    """Include robot.launch.py once per robot, robot1..robotN, on sim time, no driver."""
    count = int(LaunchConfiguration('robots').perform(context))
    robot_launch = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'robot.launch.py')
    return [IncludeLaunchDescription(
        PythonLaunchDescriptionSource(robot_launch),
        launch_arguments={'namespace': f'robot{i}', 'use_sim_time': 'true',
                          'with_driver': 'false',
                          'strategy': LaunchConfiguration('strategy')}.items())
            for i in range(1, count + 1)]


def generate_launch_description():
    """Declare the arguments, the sim world and the robots."""
    return LaunchDescription([
        DeclareLaunchArgument('robots', default_value='3', description='team size N'),
        DeclareLaunchArgument('targets', default_value='12', description='targets at start'),
        DeclareLaunchArgument('seed', default_value='1', description='sim random seed'),
        DeclareLaunchArgument('strategy', default_value='global_max',
                              description='global_max | local_gradient | cog_following'),
        Node(package=PACKAGE, executable='sim_world', name='sim_world', output='screen',
             parameters=[PathJoinSubstitution([FindPackageShare(PACKAGE), 'config',
                                               'sim_world.yaml']),
                         {'targets': LaunchConfiguration('targets'),
                          'seed': LaunchConfiguration('seed')}]),
        OpaqueFunction(function=_robots),
    ])
