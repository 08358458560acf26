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
Teammates whose clocks are offset from this robot's: nothing thrown away, nothing from the future.

Over real DDS: the planner /r3 hears /r1 (its clock 2 s ahead), /r2 (2 s behind), /r4 (an
hour ahead) and /r5 (an hour behind), each a separate process (test/processes/
probe_planner.py with clock_offset), with peer_timeout 1.5 s: shorter than every offset, so
a planner that judged freshness by the teammates' stamps would drop all four forever (or
keep a future-stamped report for an hour). The planner stamps reports on receipt with its
own clock: it plans with all five robots and every target, and forgets a teammate
peer_timeout after it falls silent, not before and not never.
"""

import json
import os

import pytest

pytestmark = pytest.mark.ros

PLANNER = 'region_tracking.nodes.planner_node'
HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(os.path.dirname(HERE), 'config', 'planner.yaml')
PROBE = os.path.join(HERE, 'processes', 'probe_planner.py')


def _team(env, robots, name):
    return env.start([PROBE, 'team', json.dumps({'rate': 5, 'robots': robots})], name=name)


def test_teammates_with_offset_clocks_are_heard_and_forgotten_on_time(ros_env):
    planner = ros_env.start_module(
        PLANNER, '--ros-args', '-r', '__ns:=/r3', '--params-file', CONFIG,
        '-p', 'bounds:=[0.0, 0.0, 100.0, 100.0]', '-p', 'update_rate:=4.0',
        '-p', 'peer_timeout:=1.5', '-p', 'strategy:=global_max', name='planner')
    _team(ros_env, [{'name': '/r3', 'pose': [20, 80], 'odometry': True}], 'own')
    offsets = {'/r1': 2.0, '/r2': -2.0, '/r4': 3600.0, '/r5': -3600.0}
    peers = {}
    for i, (name, offset) in enumerate(sorted(offsets.items())):
        peers[name] = _team(ros_env, [{'name': name, 'pose': [10 + 20 * i, 20],
                                       'targets': [[12 + 20 * i, 22]],
                                       'clock_offset': offset}], name.strip('/'))
    for name in offsets:
        planner.wait_for(f'discovered teammate {name}', timeout=90)
    # all five robots and all four targets in one plan
    planner.wait_for(r'peak of utility; 5 robot\(s\), 4 target\(s\)', timeout=90)
    assert 'forgot' not in planner.output, planner.output[-3000:]
    # the teammate an hour ahead falls silent: forgotten after peer_timeout, the rest kept
    peers['/r4'].stop()
    planner.wait_for(r'forgot /r4: silent', timeout=60)
    planner.wait_for(r'peak of utility; 4 robot\(s\), 3 target\(s\)', timeout=60)
    peers['/r5'].stop()
    planner.wait_for(r'forgot /r5: silent', timeout=60)
    assert not any(f'forgot {n}' in planner.output for n in ('/r1', '/r2')), \
        planner.output[-3000:]
    assert planner.alive()
