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
The simulated radio over DDS: the planner's `radio` parameter filters what it receives.

A planner /r3 with a partition that cuts /r1 off for the first 30 s after it starts: /r1's
team topics are discovered and its messages arrive over DDS, but the planner does not hear
it while the partition lasts; when the partition heals it hears /r1 and plans with it and
its target. A bad radio string stops the node with exit 2 and the reason.
"""

import json
import os
import time

import pytest

pytestmark = pytest.mark.ros

PLANNER = 'region_tracking.nodes.planner_node'
HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(os.path.dirname(HERE), 'config', 'planner.yaml')
PROBE = os.path.join(HERE, 'processes', 'probe_planner.py')


def _planner(env, *params):
    args = ['--ros-args', '-r', '__ns:=/r3', '--params-file', CONFIG,
            '-p', 'bounds:=[0.0, 0.0, 100.0, 100.0]', '-p', 'update_rate:=4.0']
    for item in params:
        args += ['-p', item]
    return env.start_module(PLANNER, *args, name='planner')


def test_partition_cuts_a_teammate_off_then_heals(ros_env):
    planner = _planner(ros_env, 'radio:=partition=0:30:r1|r3')
    planner.wait_for(r'simulated radio on team messages', timeout=60)
    robots = [{'name': '/r3', 'pose': [20, 80], 'odometry': True},
              {'name': '/r1', 'pose': [30, 30], 'targets': [[32, 31]]}]
    ros_env.start([PROBE, 'team', json.dumps({'rate': 5, 'robots': robots})], name='team')
    planner.wait_for(r'discovered teammate /r1', timeout=60)
    time.sleep(3.0)     # /r1's messages flow over DDS now; the partition keeps them out
    assert 'teammate /r1 heard' not in planner.output, planner.output[-3000:]
    planner.wait_for(r'teammate /r1 heard', timeout=60)      # healed
    planner.wait_for(r'peak of utility; 2 robot\(s\), 1 target\(s\)', timeout=60)
    assert planner.alive()


def test_bad_radio_string_is_refused(ros_env):
    planner = _planner(ros_env, 'radio:=loss=2')
    assert planner.wait_exit(timeout=60) == 2, planner.output
    assert 'radio' in planner.output
