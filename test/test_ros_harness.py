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

"""The test harness cleans up after itself (no ROS process needed to check it)."""

import os

from ros_harness import RosEnv


def test_close_removes_the_temporary_ros_home():
    env = RosEnv()
    os.makedirs(os.path.join(env.home, 'log', 'run'))
    with open(os.path.join(env.home, 'log', 'run', 'x.log'), 'w', encoding='utf-8') as out:
        out.write('x')
    assert env.env['ROS_HOME'] == env.home and os.path.isdir(env.home)
    env.close()
    assert not os.path.exists(env.home)
