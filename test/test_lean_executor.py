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

"""LeanExecutor: QoS events and services are polled, not lost; failures are still guarded."""

import json
import os

import pytest

pytestmark = pytest.mark.ros

PROBE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'processes',
                     'probe_lean_executor.py')


def test_services_subscriptions_and_guard(ros_env):
    """A service answers, messages flow, a failing timer is counted, the filter is right."""
    probe = ros_env.start([PROBE], name='probe')
    assert probe.wait_exit(timeout=120) == 0, probe.output
    line = next(ln for ln in probe.lines if ln.startswith('RESULT '))
    result = json.loads(line.split(' ', 1)[1])
    assert result['service'], probe.output
    assert 'use_sim_time' in result['names']
    assert result['received'] > 5
    assert result['failures'] >= 1
    assert result['sub_ok'] and result['services_filtered'] and result['events_filtered']
