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

"""GuardedNode: failing callbacks are logged and skipped on both executors of make_executor."""

import os

import pytest

pytestmark = pytest.mark.ros

PROBE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'processes',
                     'probe_guarded_node.py')


@pytest.mark.parametrize('kind, name', [('events', 'EventsExecutor'),
                                        ('single', 'SingleThreadedExecutor')])
def test_failing_callbacks_are_skipped_and_the_node_goes_on(ros_env, kind, name):
    ros_env.env['REGION_TRACKING_EXECUTOR'] = kind
    probe, result = ros_env.run_probe([PROBE])
    assert result['executor'] == name
    seen, failures = result['seen'], result['failures']
    # Messages kept coming after the first failures, on both subscriptions.
    assert seen['plain'] > 5 and seen['info'] > 5, result
    assert seen['info_has_stamp'], 'the (message, info) callback got its message info'
    assert seen['ticks'] > 5, result
    assert failures['timer 0.05 s'] == 1
    # Every other plain message failed, plus the first (message, info) one.
    assert failures['subscription chatter'] == (seen['plain'] + 1) // 2 + 1
    # The failed request was answered with the empty response, the next one normally.
    assert result['replies'][:2] == [{'success': False, 'message': ''},
                                     {'success': True, 'message': 'poked'}]
    assert failures['service poke'] == 1
    assert 'plain failure 1' in probe.output and 'Traceback' in probe.output
