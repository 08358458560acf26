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
Probe: a process whose DDS endpoints do not match each other (nodes/local_endpoints.py).

`probe_local_endpoints.py local`: the profile is enabled before the first node; node 'pub'
has a SharedPublisher of odometry/filtered, 'near' subscribes in-process, 'plain' with a
plain subscription; it publishes x = 1, 2, 3 and waits for x = 10 from another process.
`probe_local_endpoints.py remote`: publishes x = 10 until stopped. The local one prints
'RESULT {json}' with what each callback saw; exit 0.
"""

import json
import os
import sys
import time

from nav_msgs.msg import Odometry
import rclpy
from rclpy.signals import SignalHandlerOptions

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from region_tracking.nodes import in_process, local_endpoints  # noqa: E402, I100
from region_tracking.nodes.guard import GuardedNode  # noqa: E402
from region_tracking.nodes.qos import RELIABLE_QOS, SENSOR_QOS  # noqa: E402
from region_tracking.nodes.runtime import make_executor  # noqa: E402


def odometry(x: float) -> Odometry:
    msg = Odometry()
    msg.header.frame_id = 'map'
    msg.pose.pose.position.x = x
    return msg


def remote() -> int:
    """Publish x = 10 every 0.1 s until SIGINT/SIGTERM."""
    rclpy.init()
    node = GuardedNode('remote')
    pub = node.create_publisher(Odometry, 'odometry/filtered', RELIABLE_QOS)
    try:
        while rclpy.ok():
            pub.publish(odometry(10.0))
            time.sleep(0.1)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def local() -> int:
    """Publish locally, then wait for the remote x = 10; print what arrived where."""
    path = local_endpoints.enable()
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    pub_node = GuardedNode('pub')
    local_endpoints.settle(path)
    near, plain = GuardedNode('near'), GuardedNode('plain')
    seen: dict = {'near': [], 'plain': []}
    pub = in_process.create_publisher(pub_node, Odometry, 'odometry/filtered', RELIABLE_QOS)
    in_process.create_subscription(near, Odometry, 'odometry/filtered',
                                   lambda m: seen['near'].append(m.pose.pose.position.x),
                                   SENSOR_QOS)
    plain.create_subscription(Odometry, 'odometry/filtered',
                              lambda m: seen['plain'].append(m.pose.pose.position.x), SENSOR_QOS)
    nodes = [pub_node, near, plain]
    executor = make_executor()
    for node in nodes:
        executor.add_node(node)
    for x in (1.0, 2.0, 3.0):
        pub.publish(odometry(x))
    deadline = time.monotonic() + 60.0
    while 10.0 not in seen['plain'] or 10.0 not in seen['near']:
        executor.spin_once(timeout_sec=0.1)
        if time.monotonic() > deadline:
            break
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.1)
    result = {'near_local': [x for x in seen['near'] if x != 10.0],
              'plain_local': [x for x in seen['plain'] if x != 10.0],
              'near_remote': 10.0 in seen['near'], 'plain_remote': 10.0 in seen['plain'],
              'unshared': local_endpoints.unshared_local_pairs(nodes),
              'env_left': os.environ.get(local_endpoints.PROFILES_ENV)}
    print('RESULT ' + json.dumps(result), flush=True)
    executor.shutdown()
    del executor
    for node in nodes:
        node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(remote() if sys.argv[1:] == ['remote'] else local())
