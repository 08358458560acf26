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
A small stand-in for `ros2 topic echo|pub|list` where the ros2 CLI is not installed.

    python -m region_tracking.tools.topic echo /robot1/goal_pose geometry_msgs/msg/PoseStamped
    python -m region_tracking.tools.topic pub /chatter std_msgs/msg/String '{"data": "hi"}'
    python -m region_tracking.tools.topic list [--nodes]

echo prints one JSON object per message; pub fills a zero header stamp with now().
"""

from __future__ import annotations

import argparse
import array
import importlib
import json
import sys
import time
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import qos_profile_sensor_data, QoSProfile, QoSReliabilityPolicy


def message_class(type_name: str):
    """Import a message class from 'pkg/msg/Name' (or 'pkg.msg.Name')."""
    parts = type_name.replace('.', '/').split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3:
        raise ValueError(f'bad message type {type_name!r}, expected pkg/msg/Name')
    module = importlib.import_module(f'{parts[0]}.{parts[1]}')
    return getattr(module, parts[2])


def to_dict(msg: Any) -> Any:
    """Convert a ROS message (or field value) to plain JSON-able Python data."""
    if hasattr(msg, 'get_fields_and_field_types'):
        return {name: to_dict(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple, array.array)) or type(msg).__name__ == 'ndarray':
        return [to_dict(v) for v in msg]
    if isinstance(msg, bytes):
        return list(msg)
    return msg


def fill(msg: Any, data: dict) -> Any:
    """Set the fields of msg from a nested dict (the inverse of to_dict)."""
    for name, value in data.items():
        current = getattr(msg, name)
        if hasattr(current, 'get_fields_and_field_types'):
            fill(current, value)
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            field_type = msg.get_fields_and_field_types()[name]
            inner = field_type.split('<', 1)[1].rstrip('>').split(',')[0]
            cls = message_class(inner)
            setattr(msg, name, [fill(cls(), item) for item in value])
        else:
            setattr(msg, name, value)
    return msg


def _qos(reliable: bool) -> QoSProfile:
    if reliable:
        return QoSProfile(depth=10, reliability=QoSReliabilityPolicy.RELIABLE)
    return qos_profile_sensor_data


def echo(node, args) -> None:
    """Print each message on args.topic as one JSON line; stop after args.count if set."""
    cls = message_class(args.type)
    seen = [0]

    def callback(msg):
        print(json.dumps(to_dict(msg)), flush=True)
        seen[0] += 1
        if args.count and seen[0] >= args.count:
            raise SystemExit(0)

    node.create_subscription(cls, args.topic, callback, _qos(args.reliable))
    rclpy.spin(node)


def pub(node, args) -> None:
    """Publish one message at args.rate Hz, args.times times (0 = until interrupted)."""
    cls = message_class(args.type)
    publisher = node.create_publisher(cls, args.topic, _qos(not args.best_effort))
    template = json.loads(args.values) if args.values else {}
    sent = [0]

    def tick():
        msg = fill(cls(), template)
        header = getattr(msg, 'header', None)
        if header is not None and header.stamp.sec == 0 and header.stamp.nanosec == 0:
            header.stamp = node.get_clock().now().to_msg()
        publisher.publish(msg)
        sent[0] += 1
        if args.times and sent[0] >= args.times:
            raise SystemExit(0)

    node.create_timer(1.0 / args.rate, tick)
    rclpy.spin(node)


def list_topics(node, args) -> None:
    """Print the graph's topics with their types (its nodes, a topic's subscribers)."""
    time.sleep(args.wait)
    if args.subscribers:
        for info in node.get_subscriptions_info_by_topic(args.subscribers):
            print(info.node_namespace.rstrip('/') + '/' + info.node_name, flush=True)
        return
    if args.nodes:
        for name, namespace in sorted(node.get_node_names_and_namespaces()):
            print(namespace.rstrip('/') + '/' + name, flush=True)
        return
    for name, types in sorted(node.get_topic_names_and_types()):
        print(f'{name} [{", ".join(types)}]', flush=True)


def main(argv: list | None = None) -> int:
    """Parse arguments, run one sub-command, exit cleanly on SIGINT."""
    argv = sys.argv[1:] if argv is None else argv
    ros_args = rclpy.utilities.remove_ros_args(['topic'] + list(argv))[1:]
    parser = argparse.ArgumentParser(prog='topic', description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest='command', required=True)
    p_echo = sub.add_parser('echo', help='print messages as JSON lines')
    p_echo.add_argument('topic')
    p_echo.add_argument('type', help='e.g. geometry_msgs/msg/PoseStamped')
    p_echo.add_argument('--count', type=int, default=0, help='exit after this many messages')
    p_echo.add_argument('--reliable', action='store_true', help='reliable QoS (default: sensor)')
    p_pub = sub.add_parser('pub', help='publish a message repeatedly')
    p_pub.add_argument('topic')
    p_pub.add_argument('type')
    p_pub.add_argument('values', nargs='?', default='', help='JSON of the message fields')
    p_pub.add_argument('--rate', type=float, default=1.0, help='Hz')
    p_pub.add_argument('--times', type=int, default=0, help='exit after this many (0 = never)')
    p_pub.add_argument('--best-effort', action='store_true', help='best-effort (sensor) QoS')
    p_list = sub.add_parser('list', help='list topics')
    p_list.add_argument('--wait', type=float, default=1.0, help='discovery wait, s')
    p_list.add_argument('--nodes', action='store_true', help='list nodes instead of topics')
    p_list.add_argument('--subscribers', metavar='TOPIC',
                        help="list the nodes of TOPIC's subscriptions instead, one per line")
    args = parser.parse_args(ros_args)

    rclpy.init(args=['topic'] + list(argv))
    node = rclpy.create_node('topic_tool', start_parameter_services=False)
    try:
        {'echo': echo, 'pub': pub, 'list': list_topics}[args.command](node, args)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except SystemExit as stop:
        return int(stop.code or 0)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
