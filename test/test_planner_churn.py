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
Short-lived teammates leave nothing behind in the planner.

Over real DDS (test/processes/probe_planner_churn.py): 40 fake teammates join, publish for
a second and leave, three at a time. Afterwards the planner holds no subscription, no team
entry, no 'heard' name and no per-peer target cache for any of them. Before, the target
cache (used to replan on news) kept one entry per teammate ever heard.
"""

import json
import os

import pytest

pytestmark = pytest.mark.ros

PROBE = os.path.join(os.path.dirname(__file__), 'processes', 'probe_planner_churn.py')


def test_churned_peers_leave_no_state(ros_env):
    probe = ros_env.start([PROBE, '--peers', '40'], name='churn')
    found = probe.wait_for(r'retained: (\{.*\})', timeout=400)
    assert probe.wait_exit(timeout=60) == 0, probe.output[-3000:]
    kept = json.loads(found.group(1))
    assert kept['team_subs'] == 0 and kept['entries'] == 0 and kept['heard'] == 0, kept
    assert kept['known_targets'] == 0, kept
    # the planner's own: odometry/filtered (+ the map subscription, if any), no peer's
    assert kept['subscriptions'] <= 3, kept
    assert 'discovered teammate /peer39' in probe.output
