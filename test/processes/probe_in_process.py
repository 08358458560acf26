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
Probe: same-process delivery (nodes/in_process.py) on the default executor, over real DDS.

Node 'pub' has a SharedPublisher of odometry/filtered; 'near' and 'failing' subscribe to it
in-process, 'early' subscribes before the publisher exists (a plain subscription), and
'near' subscribes again after its subscription was destroyed; a transient-local 'latched'
pair is never shared. A plain publisher on another node ('foreign')
sends too, then bytes that are not CDR. Prints 'RESULT {json}' with what each callback saw; exit 0.
"""

import json
import os
import sys
import time

from nav_msgs.msg import Odometry
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from region_tracking.nodes import in_process  # noqa: E402, I100
from region_tracking.nodes.guard import GuardedNode  # noqa: E402
from region_tracking.nodes.qos import RELIABLE_QOS, SENSOR_QOS  # noqa: E402
from region_tracking.nodes.runtime import make_executor  # noqa: E402

DURABLE = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def odometry(x: float, frame: str = 'map') -> Odometry:
    msg = Odometry()
    msg.header.frame_id = frame
    msg.pose.pose.position.x = x
    return msg


def main() -> int:
    """Publish from the shared and the foreign publisher; print what arrived where."""
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    pub_node, foreign = GuardedNode('pub'), GuardedNode('foreign')
    near, failing, early = GuardedNode('near'), GuardedNode('failing'), GuardedNode('early')
    seen = {'near': [], 'failing': [], 'early': [], 'latched': []}
    in_process.create_subscription(early, Odometry, 'odometry/filtered',
                                   lambda m: seen['early'].append(m.pose.pose.position.x),
                                   SENSOR_QOS)
    shared = in_process.create_publisher(pub_node, Odometry, 'odometry/filtered', RELIABLE_QOS)
    plain = foreign.create_publisher(Odometry, 'odometry/filtered', RELIABLE_QOS)
    same_object = []

    def on_near(msg):
        seen['near'].append(msg.pose.pose.position.x)
        same_object.append(msg is sent[-1] if sent else False)

    def on_failing(msg):
        seen['failing'].append(msg.pose.pose.position.x)
        raise RuntimeError('a consumer that fails')

    near_sub = in_process.create_subscription(near, Odometry, 'odometry/filtered', on_near,
                                              SENSOR_QOS)
    in_process.create_subscription(failing, Odometry, 'odometry/filtered', on_failing,
                                   SENSOR_QOS)
    latched_pub = in_process.create_publisher(pub_node, Odometry, 'latched', DURABLE)
    latched_pub.publish(odometry(-1.0))
    in_process.create_subscription(early, Odometry, 'latched',
                                   lambda m: seen['latched'].append(m.pose.pose.position.x),
                                   DURABLE)
    nodes = [pub_node, foreign, near, failing, early]
    executor = make_executor()
    for node in nodes:
        executor.add_node(node)
    result = {'raw': {n.get_name(): [s.raw for s in n.subscriptions]
                      for n in (near, failing, early)},
              'shared_subscribers': [len(shared.subscribers), len(latched_pub.subscribers)]}

    def spin(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)

    # Wait for DDS matching (durable's reader and near's raw reader) before publishing.
    end = time.monotonic() + 20
    while shared.get_subscription_count() < 3 and time.monotonic() < end:
        spin(0.1)
    spin(0.5)
    sent = []
    for x in (1.0, 2.0, 3.0):
        sent.append(odometry(x))
        shared.publish(sent[-1])
        result.setdefault('in_call', []).append(list(seen['near']))
        spin(0.2)
    plain.publish(odometry(10.0))
    spin(1.0)
    plain.publish(b'\x00\x01not CDR at all')     # garbage from elsewhere: dropped, logged
    spin(0.5)
    result['after_foreign'] = {k: list(v) for k, v in seen.items()}
    result['same_object'] = same_object
    # The subscription destroyed: no in-process calls any more; made anew: shared again.
    near.destroy_subscription(near_sub)
    shared.publish(odometry(4.0))
    spin(0.5)
    result['after_destroy'] = list(seen['near'])
    in_process.create_subscription(near, Odometry, 'odometry/filtered', on_near, SENSOR_QOS)
    end = time.monotonic() + 20
    while shared.get_subscription_count() < 3 and time.monotonic() < end:
        spin(0.1)
    spin(0.5)
    sent.append(odometry(5.0))
    shared.publish(sent[-1])
    spin(0.5)
    result['after_anew'] = list(seen['near'])
    print('RESULT ' + json.dumps(result), flush=True)
    executor.shutdown()
    executor = None      # dropped before the nodes: runtime.spin_nodes says why
    for node in nodes:
        node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
