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
No exception inside a callback or timer kills a node or its process-mates.

Over real DDS, every node executable runs as shipped (its own main(), spin_nodes and its
executor, the callbacks guarded by ros/guarded_node.py's GuardedNode) under
test/processes/probe_faults.py, which makes every subscription, timer and service callback
it creates raise on its 1st, 4th, 7th, ... call:
the sim world, the four nodes of one `robot` process, and the RMP driver executable (the
process `robot --with-driver` starts) on the RMP emulator. Each process keeps running, its
outputs keep flowing, each node logged its skipped steps (throttled, with a count), and
SIGINT still exits 0.
Without the guard the first injected failure ends the process (and all four nodes with it).
"""

import json
import os
import re

import pytest
from region_tracking.ros.guarded_node import CallbackFailures, describe_entity
from region_tracking.tools.sim_team import sim_command

pytestmark = pytest.mark.ros

TOPIC = 'region_tracking.tools.topic'
PROBE = os.path.join(os.path.dirname(__file__), 'processes', 'probe_faults.py')
FAILED = r'\[{node}\]: .*callback failed, step skipped \((\d+) failures? so far\)'


class _Logger:
    def __init__(self):
        self.lines = []

    def error(self, text):
        self.lines.append(text)


class _Node:
    def __init__(self):
        self.logger = _Logger()

    def get_fully_qualified_name(self):
        return '/robot1/planner'

    def get_logger(self):
        return self.logger


class _Subscription:
    topic_name = '/robot1/odometry/filtered'


def test_failures_are_counted_and_logged_throttled():
    now = [0.0]
    failures = CallbackFailures(period=5.0, clock=lambda: now[0])
    node = _Node()
    what = describe_entity(_Subscription())
    assert what == '_subscription /robot1/odometry/filtered'
    for step in range(20):
        now[0] = step * 1.0
        try:
            raise ValueError('bad step')
        except ValueError as error:
            failures.report(error, what, node)
    assert failures.counts[('/robot1/planner', what)] == 20
    # t = 0, 5, 10, 15: four lines; the first with the traceback, the others with the count.
    assert len(node.logger.lines) == 4
    assert 'Traceback' in node.logger.lines[0] and 'ValueError: bad step' in node.logger.lines[0]
    assert '(16 failures so far)' in node.logger.lines[-1]
    assert 'Traceback' not in node.logger.lines[-1]


def _echo(ros_env, topic, kind, count=3, reliable=False):
    args = [TOPIC, 'echo', topic, kind, '--count', str(count)]
    args += ['--reliable'] if reliable else []
    echo = ros_env.start_module(*args)
    code = echo.wait_exit(timeout=120)
    return code, [json.loads(ln) for ln in echo.lines if ln.startswith('{')]


def _failures(proc, node):
    return [int(m.group(1)) for m in (re.search(FAILED.format(node=re.escape(node)), ln)
                                      for ln in proc.lines) if m]


def test_every_team_node_survives_failing_callbacks(ros_env):
    sim = ros_env.start([PROBE, '--fail-every', '3'] + sim_command(['robot1'], 4, 1, 1.0)[1:],
                        name='sim')
    robot = ros_env.start([PROBE, '--fail-every', '3', 'region_tracking.nodes.robot',
                           '--ros-args', '-r', '__ns:=/robot1', '-p', 'use_sim_time:=true',
                           '-p', 'strategy:=global_max'], name='robot1')
    robot.wait_for(r'robot /robot1 running localizer, tracker_adapter, planner, navigator',
                   timeout=120)
    for topic, kind in (('/robot1/odometry/filtered', 'nav_msgs/msg/Odometry'),
                        ('/robot1/team/pose', 'geometry_msgs/msg/PoseWithCovarianceStamped'),
                        ('/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped'),
                        ('/robot1/cmd_vel', 'geometry_msgs/msg/Twist'),
                        ('/sim/robots', 'geometry_msgs/msg/PoseArray')):
        code, msgs = _echo(ros_env, topic, kind)
        assert code == 0 and msgs, topic + '\n' + robot.output[-3000:] + sim.output[-2000:]
        assert sim.alive() and robot.alive(), robot.output[-3000:] + sim.output[-2000:]
    for node in ('robot1.localizer', 'robot1.tracker_adapter', 'robot1.planner',
                 'robot1.navigator'):
        assert _failures(robot, node), node + '\n' + robot.output[-4000:]
    assert _failures(sim, 'sim_world'), sim.output[-4000:]
    assert 'InjectedFault' in robot.output
    robot.stop()
    sim.stop()
    assert robot.popen.returncode == 0, robot.output[-3000:]
    assert sim.popen.returncode == 0, sim.output[-3000:]


def test_driver_survives_failing_callbacks(ros_env):
    emulator = ros_env.start_module('region_tracking.tools.rmp_emulator', '--interface',
                                    'serial', name='emulator')
    tty = emulator.wait_for(r'ready on serial (\S+)', timeout=60).group(1)
    # the driver executable as `robot --with-driver` starts it (a process of its own)
    robot = ros_env.start([PROBE, '--fail-every', '3', 'region_tracking.nodes.rmp_driver_node',
                           '--ros-args', '-r', '__ns:=/robot1', '-p', f'port:={tty}'],
                          name='rmp_driver')
    robot.wait_for(r'\[robot1.rmp_driver\]', timeout=120)
    code, msgs = _echo(ros_env, '/robot1/odom', 'nav_msgs/msg/Odometry', reliable=False)
    assert code == 0 and msgs, robot.output[-3000:]
    robot.wait_for(r'\[robot1.rmp_driver\]: .*callback failed, step skipped', timeout=60)
    assert robot.alive(), robot.output[-3000:]
    robot.stop()
    assert robot.popen.returncode == 0, robot.output[-3000:]
