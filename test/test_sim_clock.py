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

"""share_sim_clock: one /clock subscription per process, use_sim_time still per node."""

import os
import time

import pytest

pytestmark = pytest.mark.ros

PROBE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'processes',
                     'probe_sim_clock.py')


def test_nodes_on_sim_time_share_one_clock_subscription(ros_env):
    probe, result = ros_env.run_probe([PROBE])
    # Each node on sim time had its own /clock subscription; the one on wall time none.
    assert result['before'] == [1, 1, 1, 0]
    assert result['hub'] == '_sim_clock'
    shared, garbled, wall, again = result['steps']
    now = time.time()
    for step in (shared, garbled):
        assert step['reached'], step
        # Only the hub subscribes; the sim clocks follow it, the wall-time node does not.
        assert step['subscriptions'] == [0, 0, 0, 0, 1], step
        assert abs(step['clocks'][3] - now) < 600, step
    assert shared['clocks'][:3] == [5.0] * 3 and garbled['clocks'][:3] == [7.0] * 3
    assert 'subscription /clock callback failed' in probe.output   # the garbled one, logged
    # use_sim_time false on b: its clock is on wall time at once, a and c still follow /clock.
    assert wall['reached'] and abs(wall['clocks'][1] - now) < 600, wall
    assert wall['clocks'][0] == wall['clocks'][2] == 8.0
    assert wall['subscriptions'] == [0, 0, 0, 0, 1]
    # True again: b's own TimeSource subscribes, and b follows /clock with the others.
    assert again['reached'] and again['clocks'][:3] == [9.0] * 3, again
    assert again['subscriptions'] == [0, 1, 0, 0, 1]
