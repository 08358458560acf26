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
One robot on a machine with a full ROS 2 install: the RMP driver plus the four team nodes.

    ros2 launch region_tracking robot.launch.py namespace:=robot1 \
        params_file:=<share>/config/examples/two_robot_team/robot1.yaml

Each node runs as its own process under the namespace with its defaults from
config/<executable>.yaml, then params_file on top (a team member's overrides, node-specific
keys such as `/**/planner:`). This mirrors `ros2 run region_tracking robot --with-driver`,
which runs the same nodes in one process.

Radio mode (docs/deployment.md), one argument:

    ros2 launch region_tracking robot.launch.py namespace:=robot1 radio:=true

The robot's own nodes then run on local_domain, discovered on this computer only
(ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, local_peers as their static peers), and the
team_link node carries the team topics over the team's network: the environment's
ROS_DOMAIN_ID, discovery range and static peers, as in the flat mode. This mirrors
`ros2 run region_tracking robot --radio`.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare
from region_tracking.core.planner import STRATEGIES
from region_tracking.runtime.team_participant import DEFAULT_LOCAL_DOMAIN

PACKAGE = 'region_tracking'


def _config(name):
    """Return the installed path of config/<name>."""
    return PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', name])


def _node(executable, condition=None, env=None, arguments=None, **overrides):
    """Start one of the package's node executables in the robot's namespace."""
    overrides['use_sim_time'] = LaunchConfiguration('use_sim_time')
    return Node(package=PACKAGE, executable=executable, name=executable,
                namespace=LaunchConfiguration('namespace'), output='screen',
                condition=condition, additional_env=env, arguments=arguments,
                parameters=[_config(executable + '.yaml'), LaunchConfiguration('params_file'),
                            overrides])


def _robot(context):
    """Start the robot's nodes (flat mode), or its nodes on its own graph and the team_link."""
    strategy = LaunchConfiguration('strategy').perform(context)
    if strategy and strategy not in STRATEGIES:
        raise ValueError(f"strategy:={strategy} is not one of {', '.join(STRATEGIES)}")
    radio = LaunchConfiguration('radio').perform(context).strip().lower()
    if radio not in ('true', 'false'):
        raise ValueError(f'radio:={radio} is not true or false')
    env = link = None
    if radio == 'true':
        local = LaunchConfiguration('local_domain').perform(context)
        peers = LaunchConfiguration('local_peers').perform(context)
        # the robot's own graph: every node but team_link, which carries the team topics
        env = {'ROS_DOMAIN_ID': local, 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
               'ROS_STATIC_PEERS': peers}
        link = _node('team_link', arguments=['--local-domain', local, '--local-peers', peers])
    nodes = [
        _node('rmp_driver', condition=IfCondition(LaunchConfiguration('with_driver')), env=env),
        _node('localizer', env=env),
        _node('tracker_adapter', env=env),
        _node('planner', env=env, **({'strategy': strategy} if strategy else {})),
        _node('navigator', env=env),
    ]
    return nodes + ([link] if link is not None else [])


def generate_launch_description():
    """Declare the arguments and the five nodes of one robot (six in radio mode)."""
    return LaunchDescription([
        # launch's own argument: seconds from Ctrl-C (SIGINT) to SIGTERM; its default of 5 s
        # is too short for a team cleaning up at once on a loaded 2-core machine
        DeclareLaunchArgument('sigterm_timeout', default_value='20',
                              description='s a node has to exit after SIGINT before SIGTERM'),
        DeclareLaunchArgument('namespace', default_value='robot1',
                              description='the robot name; every topic lives under it'),
        DeclareLaunchArgument('params_file', default_value=_config('robot.yaml'),
                              description='per-robot overrides on top of config/<node>.yaml'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              description='follow /clock (simulation or bag replay)'),
        DeclareLaunchArgument('with_driver', default_value='true',
                              description='start the Segway RMP driver (false in simulation)'),
        DeclareLaunchArgument('strategy', default_value='',
                              description='planner strategy (' + ' | '.join(STRATEGIES)
                              + "); '' keeps the params file's"),
        DeclareLaunchArgument('radio', default_value='false',
                              description="radio mode: the robot's own graph on "
                              'local_domain, this computer only; the team through team_link '
                              '(docs/deployment.md)'),
        DeclareLaunchArgument('local_domain', default_value=str(DEFAULT_LOCAL_DOMAIN),
                              description="radio mode: the domain of the robot's own graph"),
        DeclareLaunchArgument('local_peers', default_value='',
                              description="radio mode: static peers of the robot's own graph "
                              "(its other computers), ';'-separated"),
        OpaqueFunction(function=_robot),
    ])
