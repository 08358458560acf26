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

"""local_endpoints: when a robot process's DDS endpoints may skip each other, and that they do."""

import os

import pytest
from region_tracking.nodes import local_endpoints

PROBE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'processes',
                     'probe_local_endpoints.py')


def test_only_where_every_local_pair_is_handed_in_process(tmp_path):
    reason = local_endpoints.reason_to_match
    plain = {'RMW_IMPLEMENTATION': 'rmw_fastrtps_cpp'}
    sim_team = ['-r', '__ns:=/robot1', '-r', 'map:=/map', '-p', 'use_sim_time:=true']
    assert reason(sim_team, plain) is None
    assert reason([], {}) is None
    assert 'RMW_IMPLEMENTATION' in reason([], {'RMW_IMPLEMENTATION': 'rmw_cyclonedds_cpp'})
    assert 'FASTRTPS_DEFAULT_PROFILES_FILE' in reason(
        [], {'FASTRTPS_DEFAULT_PROFILES_FILE': '/x.xml'})
    assert 'FASTDDS_DEFAULT_PROFILES_FILE' in reason(
        [], {'FASTDDS_DEFAULT_PROFILES_FILE': '/x.xml'})
    assert local_endpoints.OFF_ENV in reason([], {local_endpoints.OFF_ENV: '1'})
    assert 'driver' in reason(['-p', 'driver_process:=false'], plain)
    params = tmp_path / 'robot.yaml'
    params.write_text('/**:\n  ros__parameters:\n    driver_process: false\n')
    assert 'driver' in reason(['--params-file', str(params)], plain)
    params.write_text('/**:\n  ros__parameters:\n    nodes: [localizer]\n')
    assert reason(['--params-file', str(params)], plain) is None
    assert 'driver' in reason(['--params-file', str(tmp_path / 'missing.yaml')], plain)
    assert reason(['-r', 'cmd_vel:=/robot1/rmp/cmd_vel'], plain) == 'remap of cmd_vel'
    assert reason(['--remap', 'planner:goal_pose:=x'], plain) == 'remap of goal_pose'


@pytest.mark.ros
def test_own_endpoints_do_not_match_and_others_still_do(ros_env):
    remote = ros_env.start([PROBE, 'remote'], name='remote')
    try:
        probe, result = ros_env.run_probe([PROBE])
    finally:
        remote.stop()
    # In-process: each local message once; the plain subscription of the same process gets
    # none (the property works: were it ignored, it would get 1, 2, 3 by DDS).
    assert result['near_local'] == [1.0, 2.0, 3.0]
    assert result['plain_local'] == []
    # Another process's publisher reaches both, and the unshared pair is named.
    assert result['near_remote'] and result['plain_remote']
    assert result['unshared'] == ['/odometry/filtered (Odometry) of plain']
    assert result['env_left'] is None, 'a child process would inherit the profile'
