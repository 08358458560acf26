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

"""in_process: same-process subscribers get the message object, the DDS copy is dropped."""

import os

import pytest

pytestmark = pytest.mark.ros

PROBE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'processes',
                     'probe_in_process.py')


def test_same_process_delivery(ros_env):
    probe, result = ros_env.run_probe([PROBE])
    # Shared subscriptions are raw DDS subscriptions (the graph is unchanged); one made before
    # the publisher, and the transient-local pair, are plain.
    assert result['raw'] == {'near': [True], 'failing': [True], 'early': [False, False]}
    assert result['shared_subscribers'] == [2, 0]
    # Delivered inside publish(), as the published object itself ...
    assert result['in_call'] == [[1.0], [1.0, 2.0], [1.0, 2.0, 3.0]]
    # ... and once: the DDS copies are dropped. The foreign publisher's message comes through
    # DDS, deserialized; the plain subscription sees everything; the latched one its message.
    after = result['after_foreign']
    assert after['near'] == after['failing'] == after['early'] == [1.0, 2.0, 3.0, 10.0]
    assert after['latched'] == [-1.0]
    assert result['same_object'] == [True, True, True, False, True]
    # Bytes that are no Odometry: a warning of the subscriber's node, no callback, no crash.
    assert 'odometry/filtered: a message that is not a Odometry (16 bytes): dropped' \
        in probe.output
    # A consumer's failure is its own node's logged error; the others still got the message.
    assert '[failing]: subscription odometry/filtered callback failed' in probe.output
    # A destroyed subscription gets nothing more; one made anew is shared again.
    assert result['after_destroy'] == [1.0, 2.0, 3.0, 10.0]
    assert result['after_anew'] == [1.0, 2.0, 3.0, 10.0, 5.0]
