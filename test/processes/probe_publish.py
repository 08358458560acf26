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
Test probe: publish exactly COUNT messages once SUBSCRIBERS readers have matched.

    python test/processes/probe_publish.py TOPIC TYPE JSON COUNT [--rate HZ] [--best-effort]
        [--subscribers K] [--index-field pose.position.x]

With --index-field, message i carries i in that (dotted) field, so a reader can check that
every message arrived and in order. Prints 'published N' and exits 0.
"""

import argparse
import json
import os
import sys
import time

import rclpy
from rclpy.qos import qos_profile_sensor_data, QoSProfile, QoSReliabilityPolicy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))

from region_tracking.tools.topic import fill, message_class  # noqa: E402


def set_dotted(msg, dotted, value):
    """Set msg.a.b.c = value for dotted 'a.b.c'."""
    *path, last = dotted.split('.')
    for name in path:
        msg = getattr(msg, name)
    setattr(msg, last, type(getattr(msg, last))(value))


def main():
    """Wait for subscribers, publish COUNT messages, exit."""
    parser = argparse.ArgumentParser()
    parser.add_argument('topic')
    parser.add_argument('type')
    parser.add_argument('values')
    parser.add_argument('count', type=int)
    parser.add_argument('--rate', type=float, default=20.0)
    parser.add_argument('--best-effort', action='store_true')
    parser.add_argument('--subscribers', type=int, default=1)
    parser.add_argument('--index-field', default='')
    parser.add_argument('--timeout', type=float, default=60.0)
    args = parser.parse_args()
    rclpy.init()
    node = rclpy.create_node('probe_publish', start_parameter_services=False)
    cls = message_class(args.type)
    qos = qos_profile_sensor_data if args.best_effort else QoSProfile(
        depth=50, reliability=QoSReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(cls, args.topic, qos)
    deadline = time.monotonic() + args.timeout
    while pub.get_subscription_count() < args.subscribers:
        if time.monotonic() > deadline:
            print('no subscriber matched', flush=True)
            return 1
        rclpy.spin_once(node, timeout_sec=0.1)
    time.sleep(0.5)
    template = json.loads(args.values)
    for i in range(args.count):
        msg = fill(cls(), template)
        header = getattr(msg, 'header', None)
        if header is not None:
            header.stamp = node.get_clock().now().to_msg()
        if args.index_field:
            set_dotted(msg, args.index_field, i)
        pub.publish(msg)
        rclpy.spin_once(node, timeout_sec=1.0 / args.rate)
    print(f'published {args.count}', flush=True)
    time.sleep(1.0)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
