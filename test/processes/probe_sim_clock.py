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
Probe: three nodes on sim time and one on wall time share one /clock subscription.

A fourth node publishes /clock. The probe steps through: shared (times 5 s, then a garbled
message, then 7 s), one node's use_sim_time set false (wall time) and true again (its own
subscription back), and prints 'RESULT {json}' with the clocks' readings and the
subscription counts at each step; exit 0.
"""

import json
import os
import sys
import time

import rclpy
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from region_tracking.ros.guarded_node import GuardedNode  # noqa: E402, I100
from region_tracking.runtime.clock_subscription import (  # noqa: E402
    clock_subscriptions, share_sim_clock)
from region_tracking.runtime.executor import make_executor  # noqa: E402


def main() -> int:
    """Run the steps; print the result."""
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    sim = Parameter('use_sim_time', value=True)
    nodes = [GuardedNode(name, parameter_overrides=[sim]) for name in ('a', 'b', 'c')]
    wall = GuardedNode('wall')
    clock_pub = GuardedNode('clock_pub')
    pub = clock_pub.create_publisher(Clock, '/clock', 10)
    before = [len(clock_subscriptions(n)) for n in nodes + [wall]]
    hub = share_sim_clock(nodes + [wall])
    executor = make_executor()
    for node in nodes + [wall, clock_pub, hub]:
        executor.add_node(node)
    result = {'before': before, 'hub': hub.get_name(), 'steps': []}

    def publish_until(sec, nanosec, check, timeout=10.0):
        end = time.monotonic() + timeout
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = sec, nanosec
        next_publish = 0.0
        while time.monotonic() < end:
            if time.monotonic() >= next_publish:    # 20 Hz: spin_once returns at each message
                pub.publish(msg)
                next_publish = time.monotonic() + 0.05
            executor.spin_once(timeout_sec=0.05)
            if check():
                return True
        return False

    def readings():
        return [n.get_clock().now().nanoseconds * 1e-9 for n in nodes + [wall]]

    def step(name, ok):
        result['steps'].append({
            'step': name, 'reached': ok, 'clocks': readings(),
            'subscriptions': [len(clock_subscriptions(n)) for n in nodes + [wall, hub]]})

    step('shared at 5 s', publish_until(5, 0, lambda: readings()[:3] == [5.0] * 3))
    # Garbled: a negative time; the hub's guarded callback drops it, the next one still counts.
    publish_until(-3, 0, lambda: False, timeout=0.5)
    step('after garbled, 7 s', publish_until(7, 0, lambda: readings()[:3] == [7.0] * 3))
    nodes[1].set_parameters([Parameter('use_sim_time', value=False)])
    step('b on wall time', publish_until(8, 0, lambda: readings()[0] == 8.0))
    nodes[1].set_parameters([Parameter('use_sim_time', value=True)])
    step('b on sim time again', publish_until(9, 0, lambda: readings()[:3] == [9.0] * 3))
    print('RESULT ' + json.dumps(result), flush=True)
    executor.shutdown()
    executor = None      # dropped before the nodes: runtime.spin_nodes says why
    for node in nodes + [wall, clock_pub, hub]:
        node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
