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
Probe: a GuardedNode on the package's executor (make_executor) keeps working past failures.

One node publishes to itself and calls its own service. Its message-only subscription fails
on every other message, its (message, info) subscription on the first, its timer on the
first tick and its service on the first request. After 3 s it prints one line
'RESULT {json}' with what arrived and what was counted, and exits 0.
"""

import json
import os
import sys
import time

import rclpy
from std_msgs.msg import String
from std_srvs.srv import Trigger

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from region_tracking.ros.guarded_node import GuardedNode  # noqa: E402, I100
from region_tracking.runtime.executor import make_executor  # noqa: E402


class Faulty(GuardedNode):
    """Callbacks that fail now and then."""

    def __init__(self):
        super().__init__('guarded_probe', start_parameter_services=False)
        self.seen = {'plain': 0, 'info': 0, 'ticks': 0, 'requests': 0, 'info_has_stamp': False}
        self.pub = self.create_publisher(String, 'chatter', 10)
        self.create_subscription(String, 'chatter', self.on_plain, 10)
        self.create_subscription(String, 'chatter', self.on_info, 10)
        self.create_timer(0.05, self.on_tick)
        self.create_service(Trigger, 'poke', self.on_poke)

    def on_plain(self, msg):
        self.seen['plain'] += 1
        if self.seen['plain'] % 2 == 1:
            raise ValueError(f'plain failure {self.seen["plain"]}')

    def on_info(self, msg, info):
        self.seen['info'] += 1
        self.seen['info_has_stamp'] = info['source_timestamp'] > 0
        if self.seen['info'] == 1:
            raise KeyError('info failure')

    def on_tick(self):
        self.seen['ticks'] += 1
        if self.seen['ticks'] == 1:
            raise RuntimeError('tick failure')
        self.pub.publish(String(data=str(self.seen['ticks'])))

    def on_poke(self, request, response):
        self.seen['requests'] += 1
        if self.seen['requests'] == 1:
            raise ZeroDivisionError('poke failure')
        response.success = True
        response.message = 'poked'
        return response


def main() -> int:
    """Spin the faulty node for 3 s, call its service twice, print the RESULT line."""
    rclpy.init()
    executor = make_executor()
    node = Faulty()
    client = node.create_client(Trigger, 'poke')
    executor.add_node(node)
    replies = []
    deadline = time.monotonic() + 3.0
    future = None
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
        if future is None and len(replies) < 2 and client.service_is_ready():
            future = client.call_async(Trigger.Request())
        if future is not None and future.done():
            reply = future.result()
            replies.append({'success': reply.success, 'message': reply.message})
            future = None
    counts = {what: count for (_, what), count in node._failures().counts.items()}
    print('RESULT ' + json.dumps({'seen': node.seen, 'replies': replies, 'failures': counts,
                                  'executor': type(executor).__name__}), flush=True)
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
