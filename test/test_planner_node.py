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
The planner node over real DDS: teammates are other processes (test/processes/probe_planner.py).

Covers the paper's worked example (Section 3.2), teammates leaving (forgotten after
peer_timeout) and joining (picked up without a restart), malformed team messages (dropped
with a warning), and parameters (validated at start and at run time; strategy switch live).
"""

import json
import math
import os

import pytest

pytestmark = pytest.mark.ros

PLANNER = 'region_tracking.nodes.planner_node'
TOOL = 'region_tracking.tools.topic'
HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(os.path.dirname(HERE), 'config', 'planner.yaml')
PROBE = os.path.join(HERE, 'processes', 'probe_planner.py')
GROUP1 = [[28, 29], [31, 32], [29, 31], [32, 28], [30, 33], [27, 30]]
GROUP2 = [[79, 81], [82, 79]]
LONE = [75.0, 35.0]


def start_planner(env, ns='/r3', *params):
    """Start the planner in ns with config/planner.yaml and extra -p params."""
    args = ['--ros-args', '-r', f'__ns:={ns}', '--params-file', CONFIG,
            '-p', 'bounds:=[0.0, 0.0, 100.0, 100.0]', '-p', 'update_rate:=4.0']
    for param in params:
        args += ['-p', param]
    return env.start_module(PLANNER, *args, name='planner')


def start_team(env, robots, name='probe'):
    """Start a probe process playing robots."""
    return env.start([PROBE, 'team', json.dumps({'rate': 5, 'robots': robots})], name=name)


def messages(proc):
    """Return the JSON messages an echo process printed so far."""
    return proc.messages()


def wait_message(proc, predicate, timeout=90.0):
    """Wait for a message of an echo process satisfying predicate; return it."""
    return proc.first_message(predicate, timeout)[1]


def goal_xy(msg):
    """Return (x, y) of a PoseStamped JSON message."""
    return msg['pose']['position']['x'], msg['pose']['position']['y']


def test_paper_worked_example_over_dds(ros_env):
    planner = start_planner(ros_env, '/r3', 'map_rate:=1.0')
    goals = ros_env.start_module(TOOL, 'echo', '/r3/goal_pose', 'geometry_msgs/msg/PoseStamped',
                                 '--reliable', name='echo_goal')
    start_team(ros_env, [{'name': '/r1', 'pose': [30, 30], 'targets': GROUP1}], 'probe_r1')
    start_team(ros_env, [{'name': '/r2', 'pose': [80, 80], 'targets': GROUP2 + [LONE]},
                         {'name': '/r3', 'pose': [20, 80], 'odometry': True}], 'probe_r2')
    msg = wait_message(goals, lambda m: math.dist(goal_xy(m), LONE) <= 2.0)
    assert msg['header']['frame_id'] == 'map'
    planner.wait_for(r'global_max: peak of utility; 3 robot\(s\), 9 target\(s\)', timeout=60)
    urgency = ros_env.start_module(TOOL, 'echo', '/r3/planner/urgency',
                                   'nav_msgs/msg/OccupancyGrid', '--reliable', '--count', '1',
                                   name='echo_urgency')
    assert urgency.wait_exit(timeout=90) == 0, urgency.output[-2000:]
    grid = messages(urgency)[0]
    info = grid['info']
    assert (info['width'], info['height'], info['resolution']) == (100, 100, 1.0)
    data = grid['data']
    assert min(data) >= 0 and max(data) == 100

    def cell(x, y):
        return data[int(y) * info['width'] + int(x)]
    # Urgency is low over the watched groups and highest at the lone target.
    assert cell(*LONE) >= 90
    assert cell(30, 30) < 50 and cell(80, 80) < 50
    assert all(math.isfinite(v) for m in messages(goals) for v in goal_xy(m))


def test_teammate_leaves_and_joins(ros_env):
    planner = start_planner(ros_env, '/r3', 'peer_timeout:=2.0')
    goals = ros_env.start_module(TOOL, 'echo', '/r3/goal_pose', 'geometry_msgs/msg/PoseStamped',
                                 '--reliable', name='echo_goal')
    start_team(ros_env, [{'name': '/r3', 'pose': [20, 80], 'odometry': True}], 'probe_odom')
    leaver = start_team(ros_env, [{'name': '/r1', 'pose': [30, 30],
                                   'targets': GROUP1 + [LONE]}], 'probe_r1')
    wait_message(goals, lambda m: math.dist(goal_xy(m), LONE) <= 2.0)
    planner.wait_for(r'discovered teammate /r1', timeout=60)
    # /r1 falls silent: forgotten after peer_timeout, and with it every known target.
    leaver.stop()
    planner.wait_for(r'forgot /r1: silent', timeout=60)
    planner.wait_for(r'no targets known: exploring', timeout=60)
    seen = len(messages(goals))
    # A new teammate joins mid-run: picked up without a restart, its target becomes the goal.
    start_team(ros_env, [{'name': '/r4', 'pose': [80, 20], 'targets': [[40, 60]]}], 'probe_r4')
    planner.wait_for(r'discovered teammate /r4', timeout=60)
    wait_message(goals, lambda m: math.dist(goal_xy(m), (40, 60)) <= 2.0
                 and messages(goals).index(m) >= seen)
    planner.wait_for(r'peak of utility; 2 robot\(s\), 1 target\(s\)', timeout=60)
    assert planner.alive()


def test_malformed_messages_dropped_and_parameters(ros_env):
    planner = start_planner(ros_env, '/r3')
    goals = ros_env.start_module(TOOL, 'echo', '/r3/goal_pose', 'geometry_msgs/msg/PoseStamped',
                                 '--reliable', name='echo_goal')
    nan = float('nan')
    start_team(ros_env, [
        {'name': '/r3', 'pose': [20, 80], 'odometry': True},
        {'name': '/r3', 'pose': [20, 80], 'targets': []},     # own team topics = itself
        {'name': '/r1', 'pose': [30, 30], 'targets': [[60, 60]]},
        {'name': '/r5', 'pose': [nan, 10], 'targets': []},
        {'name': '/r6', 'pose': [50, 50], 'frame': 'odom', 'targets': []},
        {'name': '/r7', 'pose': [10, 10], 'targets': [[12, 12]], 'targets_frame': 'base_link'},
        {'name': '/r8', 'pose': [90, 10], 'targets': [[nan, 3.0]]},
        {'name': '/r9', 'pose': [500, 10], 'targets': []},
        {'name': '/r10', 'pose': [40, 40], 'cov': -1.0, 'targets': []},
    ])
    planner.wait_for(r'dropped team/pose of /r5: non-finite pose', timeout=60)
    planner.wait_for(r"dropped team/pose of /r6: frame 'odom'", timeout=60)
    planner.wait_for(r"dropped team/targets of /r7: frame 'base_link'", timeout=60)
    planner.wait_for(r'dropped team/targets of /r8: non-finite target', timeout=60)
    planner.wait_for(r'dropped team/pose of /r9: pose \(500.00, 10.00\) outside bounds',
                     timeout=60)
    planner.wait_for(r'dropped team/pose of /r10: xy covariance is not symmetric positive',
                     timeout=60)
    # its own broadcast is subscribed to (a fallback for its own pose), not a 'teammate'
    planner.wait_for(r'subscribed to our own /r3/team/pose', timeout=60)
    assert 'discovered teammate /r3' not in planner.output
    # Only the sound reports count: self (once, though heard on odometry and on its own team
    # topics), /r1 and /r7, /r8 (valid poses); one target, at (60, 60).
    planner.wait_for(r'goal \(59.50, 60.50\) \[global_max: peak of utility; 4 robot\(s\), '
                     r'1 target\(s\)\]', timeout=60)
    # Run-time parameters: a live strategy switch; bad values refused with a reason.
    setter = ros_env.start([PROBE, 'set', '/r3/planner', json.dumps({
        'strategy': 'bogus'})], name='set_bad')
    assert setter.wait_exit(timeout=90) == 0, setter.output
    assert 'set strategy refused' in setter.output and 'must be one of' in setter.output
    setter = ros_env.start([PROBE, 'set', '/r3/planner', json.dumps({
        'region_model': 'binary', 'region_radius': 0.5})], name='set_cross')
    assert setter.wait_exit(timeout=90) == 0, setter.output
    assert 'refused' in setter.output and 'region_radius' in setter.output
    setter = ros_env.start([PROBE, 'set', '/r3/planner', json.dumps({
        'strategy': 'cog_following'})], name='set_cog')
    assert setter.wait_exit(timeout=90) == 0, setter.output
    assert 'set strategy ok' in setter.output
    planner.wait_for(r'cog_following: no target in view: exploring', timeout=60)
    assert planner.alive()
    assert '5 robot(s)' not in planner.output     # own team topics never made a 5th robot
    assert all(math.isfinite(v) for m in messages(goals) for v in goal_xy(m))


def test_bad_startup_parameter_is_refused(ros_env):
    planner = start_planner(ros_env, '/r3', 'regularisation:=-1.0')
    assert planner.wait_exit(timeout=60) == 2
    assert "parameter 'regularisation'" in planner.output
    planner = start_planner(ros_env, '/r3', 'grid_resolution:=2.0', 'gradient_horizon:=1.0')
    assert planner.wait_exit(timeout=60) == 2
    assert 'gradient_horizon' in planner.output
