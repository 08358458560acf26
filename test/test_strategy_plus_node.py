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
The planner node runs region_plus and acmommt on real robots (DDS) and refuses the oracle.

The team is the paper's worked example (Section 3.2) played by the planner probe: r1 watches
six targets near (30, 30), r2 two near (80, 80) and a lone one at (75, 35); the node plans
for r3 at (20, 80).
"""

import json
import math
import os
import time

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


def start_planner(env, *params):
    """Start the planner of /r3 on a 100 x 100 m map with extra -p params."""
    args = ['--ros-args', '-r', '__ns:=/r3', '--params-file', CONFIG,
            '-p', 'bounds:=[0.0, 0.0, 100.0, 100.0]', '-p', 'update_rate:=4.0']
    for param in params:
        args += ['-p', param]
    return env.start_module(PLANNER, *args, name='planner')


def start_example_team(env):
    """Play r1, r2 (teammates with targets) and r3's own odometry with the probe."""
    team = [{'name': '/r1', 'pose': [30, 30], 'targets': GROUP1},
            {'name': '/r2', 'pose': [80, 80], 'targets': GROUP2 + [LONE]},
            {'name': '/r3', 'pose': [20, 80], 'odometry': True}]
    return env.start([PROBE, 'team', json.dumps({'rate': 5, 'robots': team})], name='probe')


def wait_goal(proc, timeout=90.0):
    """Wait for a goal_pose JSON line from an echo process; return (x, y)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for line in list(proc.lines):
            if line.startswith('{'):
                msg = json.loads(line)
                assert msg['header']['frame_id'] == 'map'
                p = msg['pose']['position']
                return p['x'], p['y']
        if not proc.alive():
            break
        time.sleep(0.2)
    raise AssertionError(f'no goal in {timeout} s\n{proc.output[-2000:]}')


def test_region_plus_and_acmommt_plan_over_dds(ros_env):
    planner = start_planner(ros_env, 'strategy:=region_plus', 'plus_prior:=false',
                            'plus_memory_horizon:=20.0')
    goals = ros_env.start_module(TOOL, 'echo', '/r3/goal_pose',
                                 'geometry_msgs/msg/PoseStamped', '--reliable', name='echo')
    start_example_team(ros_env)
    planner.wait_for(r'region_plus: own place in the team placement', timeout=90)
    x, y = wait_goal(goals)
    assert math.isfinite(x) and math.isfinite(y) and 0 <= x <= 100 and 0 <= y <= 100
    # Live switches: oracle refused, acmommt taken (r3: no target within do4, no teammate
    # within dr2, so it explores).
    setter = ros_env.start([PROBE, 'set', '/r3/planner', json.dumps({'strategy': 'oracle'})],
                           name='set_oracle')
    assert setter.wait_exit(timeout=90) == 0, setter.output
    assert 'set strategy refused' in setter.output
    setter = ros_env.start([PROBE, 'set', '/r3/planner', json.dumps({'strategy': 'acmommt'})],
                           name='set_acmommt')
    assert setter.wait_exit(timeout=90) == 0, setter.output
    assert 'set strategy ok' in setter.output
    planner.wait_for(r'acmommt: no target within do4, no teammate within dr2', timeout=90)
    assert planner.alive()


def test_acmommt_node_starts_and_oracle_is_refused(ros_env):
    planner = start_planner(ros_env, 'strategy:=acmommt', 'acmommt_do4:=80.0')
    start_example_team(ros_env)
    planner.wait_for(r'\[acmommt: resultant', timeout=90)
    planner.stop()
    refused = start_planner(ros_env, 'strategy:=oracle')
    assert refused.wait_exit(timeout=60) == 2
    assert "parameter 'strategy'" in refused.output
    bad = start_planner(ros_env, 'strategy:=acmommt', 'acmommt_do1:=9.0')
    assert bad.wait_exit(timeout=60) == 2
    assert 'do1' in bad.output
