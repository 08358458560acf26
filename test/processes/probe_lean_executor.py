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
Probe for test_lean_executor: one node on a LeanExecutor, served from another node.

Prints 'RESULT {json}' with the parameter names listed through the service, the messages
received, the failures counted and what can_execute says between polls.
"""

import json
import os
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(
    __file__)))))


def main() -> int:
    """Run the probe; return 0."""
    from rcl_interfaces.srv import ListParameters
    import rclpy
    from rclpy.event_handler import EventHandler
    from rclpy.service import Service
    from region_tracking.nodes.lean_executor import LeanExecutor
    from std_msgs.msg import String

    rclpy.init()
    node = rclpy.create_node('lean_test')
    got = []
    node.create_subscription(String, 'chatter', lambda m: got.append(m.data), 10)
    pub = node.create_publisher(String, 'chatter', 10)
    node.create_timer(0.02, lambda: pub.publish(String(data='x')))
    node.create_timer(0.05, lambda: 1 / 0)          # a failing callback: logged, skipped
    executor = LeanExecutor(service_period=0.2, event_period=1.0)
    executor.add_node(node)
    client_node = rclpy.create_node('lean_client')
    client = client_node.create_client(ListParameters, '/lean_test/list_parameters')
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    result = {}
    try:
        result['service'] = client.wait_for_service(timeout_sec=20.0)
        future = client.call_async(ListParameters.Request())
        deadline = time.monotonic() + 20.0
        while not future.done() and time.monotonic() < deadline:
            rclpy.spin_until_future_complete(client_node, future, timeout_sec=0.1)
        result['names'] = list(future.result().result.names) if future.done() else []
        time.sleep(2.0)
        result['received'] = len(got)
        result['failures'] = sum(executor.failures.counts.values())
        executor._with_events = executor._with_services = False
        result['sub_ok'] = all(executor.can_execute(s) for s in node.subscriptions)
        result['services_filtered'] = not any(
            executor.can_execute(s) for s in node.services if type(s) is Service)
        result['events_filtered'] = not any(
            executor.can_execute(w) for w in node.waitables if type(w) is EventHandler)
    finally:
        executor.shutdown()
        thread.join(timeout=5.0)
    print('RESULT ' + json.dumps(result), flush=True)
    client_node.destroy_node()
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
