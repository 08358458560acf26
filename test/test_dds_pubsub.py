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

"""The DDS harness works: two separate processes exchange messages over real DDS."""

import json
import time

import pytest
from ros_harness import RosEnv

pytestmark = pytest.mark.ros

TOOL = 'region_tracking.tools.topic'


def test_cross_process_publish_subscribe(ros_env):
    echo = ros_env.start_module(TOOL, 'echo', '/chatter', 'std_msgs/msg/String',
                                '--count', '3', '--reliable')
    ros_env.start_module(TOOL, 'pub', '/chatter', 'std_msgs/msg/String', '{"data": "hello"}',
                         '--rate', '10')
    assert echo.wait_exit(timeout=60) == 0, echo.output
    messages = [json.loads(line) for line in echo.lines if line.startswith('{')]
    assert messages == [{'data': 'hello'}] * 3


def test_domains_are_isolated(ros_env):
    other = RosEnv()
    try:
        assert other.domain_id != ros_env.domain_id
        echo = other.start_module(TOOL, 'echo', '/chatter', 'std_msgs/msg/String', '--count', '1')
        ros_env.start_module(TOOL, 'pub', '/chatter', 'std_msgs/msg/String', '{"data": "x"}',
                             '--rate', '20', '--best-effort')
        time.sleep(3.0)
        assert echo.alive(), 'a message crossed ROS domains'
    finally:
        other.close()


def test_stamped_message_roundtrip(ros_env):
    echo = ros_env.start_module(TOOL, 'echo', '/robot1/goal_pose',
                                'geometry_msgs/msg/PoseStamped', '--count', '1', '--reliable')
    ros_env.start_module(TOOL, 'pub', '/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped',
                         json.dumps({'header': {'frame_id': 'map'},
                                     'pose': {'position': {'x': 1.5, 'y': -2.0}}}),
                         '--rate', '10')
    assert echo.wait_exit(timeout=60) == 0, echo.output
    msg = json.loads([line for line in echo.lines if line.startswith('{')][0])
    assert msg['header']['frame_id'] == 'map'
    assert msg['header']['stamp']['sec'] > 0
    assert msg['pose']['position']['x'] == 1.5
