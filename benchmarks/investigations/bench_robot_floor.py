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
What rclpy alone costs for a robot process's traffic: the floor under bench_robot.py.

The scenario of bench_robot.py (the sim's sensors for robot1, three teammates, the robot's
default config) runs with the real `robot` process first. A survey child reads, from the
ROS graph, every topic the robot's nodes subscribe to and publish (type and QoS, per node),
counts how often each published topic carries a message over a window, and keeps one real
message of each. Then the robot is replaced by a *mirror*: the same nodes (names, parameter
services), the same subscriptions with callbacks that do nothing, and the same publishers
sending the kept message at the counted rates. The mirror publishes from the callbacks of
its busiest subscription (every k-th message), so it adds no timer wake-ups of its own:
its CPU is a floor under any rclpy robot process with this traffic, whatever its
callbacks compute. Both are measured on the chosen executor(s), CPU time from /proc.

    python benchmarks/investigations/bench_robot_floor.py [--executor events|single|both] \
        [--window 20]
"""

from __future__ import annotations

import argparse
import base64
import collections
import json
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BENCHMARKS = os.path.dirname(HERE)
ROOT = os.path.dirname(BENCHMARKS)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)
sys.path.insert(0, BENCHMARKS)

import bench_robot  # noqa: E402 - the scenario and the CPU sampling are bench_robot's
from region_tracking.tools.topic import message_class  # noqa: E402

ROBOT = 'robot1'
NODES = ('localizer', 'tracker_adapter', 'planner', 'navigator')
SURVEY_WINDOW = 10.0      # s of counting the robot's publications
#: Topics every node has that carry nothing of the robot's work.
IGNORED = ('/rosout', '/parameter_events')


def _qos_dict(qos) -> dict:
    return {'reliability': int(qos.reliability), 'durability': int(qos.durability),
            'history': int(qos.history), 'depth': int(qos.depth) or 10}


def _qos(entry: dict):
    from rclpy.qos import (QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile,
                           QoSReliabilityPolicy)
    history = QoSHistoryPolicy(entry['history'])
    if history not in (QoSHistoryPolicy.KEEP_LAST, QoSHistoryPolicy.KEEP_ALL):
        history = QoSHistoryPolicy.KEEP_LAST
    reliability = QoSReliabilityPolicy(entry['reliability'])
    durability = QoSDurabilityPolicy(entry['durability'])
    return QoSProfile(history=history, depth=max(1, entry['depth']),
                      reliability=reliability, durability=durability)


def survey(out_path: str) -> int:
    """Child: write the robot's subscriptions, publications, rates and samples as JSON."""
    import rclpy
    from rclpy.serialization import serialize_message
    from region_tracking.ros.qos import SENSOR_QOS

    rclpy.init()
    node = rclpy.create_node('floor_survey', start_parameter_services=False)
    ns = f'/{ROBOT}'
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.2)
        names = {(n, s) for n, s in node.get_node_names_and_namespaces()}
        if all((name, ns) in names for name in NODES):
            break
    plan = {'nodes': {}}
    published = {}
    for name in NODES:
        subs = node.get_subscriber_names_and_types_by_node(name, ns)
        pubs = node.get_publisher_names_and_types_by_node(name, ns)
        entry = {'subscriptions': [], 'publishers': []}
        for kind, found, info in (('subscriptions', subs, node.get_subscriptions_info_by_topic),
                                  ('publishers', pubs, node.get_publishers_info_by_topic)):
            for topic, types in found:
                if topic in IGNORED or not types:
                    continue
                qos = [i.qos_profile for i in info(topic)
                       if i.node_name == name and i.node_namespace == ns]
                entry[kind].append({'topic': topic, 'type': types[0],
                                    'qos': _qos_dict(qos[0]) if qos else None})
                if kind == 'publishers':
                    published[topic] = types[0]
        plan['nodes'][name] = entry
    counts = collections.Counter()
    samples = {}

    def counter(topic):
        def on_message(msg):
            counts[topic] += 1
            samples.setdefault(topic, msg)
        return on_message
    for topic, type_name in published.items():
        node.create_subscription(message_class(type_name), topic, counter(topic), SENSOR_QOS
                                 if 'map' not in topic else 10)
    end = time.monotonic() + 2.0
    while time.monotonic() < end:        # discovery
        rclpy.spin_once(node, timeout_sec=0.1)
    counts.clear()
    start = time.monotonic()
    while time.monotonic() < start + SURVEY_WINDOW:
        rclpy.spin_once(node, timeout_sec=0.05)
    wall = time.monotonic() - start
    plan['rates'] = {topic: counts[topic] / wall for topic in published}
    plan['samples'] = {topic: base64.b64encode(serialize_message(msg)).decode('ascii')
                       for topic, msg in samples.items()}
    with open(out_path, 'w', encoding='utf-8') as handle:
        json.dump(plan, handle, indent=1)
    node.destroy_node()
    rclpy.shutdown()
    return 0


def mirror(plan_path: str) -> int:
    """Child: the robot's nodes with do-nothing subscriptions and the counted publications."""
    import rclpy
    from rclpy.node import Node
    from rclpy.serialization import deserialize_message
    from region_tracking.ros.qos import SENSOR_QOS
    from region_tracking.runtime.executor import make_executor

    with open(plan_path, encoding='utf-8') as handle:
        plan = json.load(handle)
    rclpy.init()
    nodes, outputs = [], []
    busiest = None          # (expected rate, node, topic, type, qos) of the driving input
    rates = plan['rates']
    for name, entry in plan['nodes'].items():
        node = Node(name, namespace=f'/{ROBOT}')
        nodes.append(node)
        for pub in entry['publishers']:
            rate = rates.get(pub['topic'], 0.0)
            sample = plan['samples'].get(pub['topic'])
            publisher = node.create_publisher(message_class(pub['type']), pub['topic'],
                                              _qos(pub['qos']) if pub['qos'] else 10)
            if rate > 0.0 and sample:
                msg = deserialize_message(base64.b64decode(sample), message_class(pub['type']))
                outputs.append([publisher, msg, rate, 0.0])
        for sub in entry['subscriptions']:
            nodes_subs = (node, sub['topic'], message_class(sub['type']),
                          _qos(sub['qos']) if sub['qos'] else SENSOR_QOS)
            if '/imu' in sub['topic'] and busiest is None:
                busiest = nodes_subs
            node.create_subscription(nodes_subs[2], sub['topic'], lambda msg: None,
                                     nodes_subs[3])
    if busiest is None:
        raise SystemExit('mirror: no IMU subscription to drive the publications from: '
                         + json.dumps(plan['nodes']))
    driver_rate = 50.0
    last = [time.monotonic()]

    def on_driver(msg):
        # publish every output at its rate from this callback: no extra wake-ups
        now = time.monotonic()
        dt, last[0] = now - last[0], now
        for item in outputs:
            item[3] += item[2] * dt
            while item[3] >= 1.0:
                item[3] -= 1.0
                item[0].publish(item[1])
    busiest[0].create_subscription(busiest[2], busiest[1], on_driver, busiest[3])
    print(f'mirror up: {sum(len(e["subscriptions"]) for e in plan["nodes"].values()) + 1} '
          f'subscriptions, {len(outputs)} publications driven at {driver_rate:g} Hz',
          flush=True)
    executor = make_executor()
    for node in nodes:
        executor.add_node(node)
    try:
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.5)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    return 0


def measure(window: float, executor: str) -> dict:
    """Return {'robot': cpu result, 'mirror': cpu result, 'plan': survey} for one executor."""
    from ros_harness import RosEnv
    from region_tracking.runtime.executor import EXECUTOR_ENV
    from region_tracking.tools.sim_team import robot_command, sim_command
    env = RosEnv()
    env.env[EXECUTOR_ENV] = executor
    plan_path = tempfile.mktemp(prefix='robot_floor_', suffix='.json')
    result = {}
    try:
        env.start(sim_command([ROBOT], 12, 3, 1.0, ['publish_clock:=false', 'odom_rate:=50.0'],
                              poses=[25.0, 10.0, 1.57]), name='sim')
        env.start([os.path.join(BENCHMARKS, 'bench_robot.py'), '--teammates',
                   str(bench_robot.TEAMMATES)], name='team')
        robot = env.start(robot_command(ROBOT, 'global_max', sim_time=False), name=ROBOT)
        robot.wait_for(r'goal \(', timeout=120)
        robot.wait_for(r'teammate /robot4 heard', timeout=60)
        time.sleep(bench_robot.WARMUP)
        result['robot'] = bench_robot.sample_cpu(robot.popen.pid, window)
        probe = env.start([os.path.abspath(__file__), '--survey', plan_path], name='survey')
        if probe.wait_exit(timeout=120) != 0:
            raise RuntimeError(f'survey failed:\n{probe.output[-3000:]}')
        robot.stop()
        mirror_proc = env.start([os.path.abspath(__file__), '--mirror', plan_path],
                                name='mirror')
        mirror_proc.wait_for('mirror up', timeout=60)
        time.sleep(bench_robot.WARMUP)
        result['mirror'] = bench_robot.sample_cpu(mirror_proc.popen.pid, window)
        with open(plan_path, encoding='utf-8') as handle:
            result['plan'] = json.load(handle)
    finally:
        env.close()
        if os.path.exists(plan_path):
            os.remove(plan_path)
    return result


def run(window: float = bench_robot.WINDOW, executors=('events', 'single')) -> list:
    """Return benchmark rows: robot and mirror CPU per executor."""
    rows = []
    for kind in executors:
        result = measure(window, kind)
        robot, floor = result['robot']['cpu'], result['mirror']['cpu']
        messages = sum(result['plan']['rates'].values())
        subs = sum(len(e['subscriptions']) for e in result['plan']['nodes'].values())
        rows.append({
            'name': f'rclpy floor of a robot process ({kind}): same topics, callbacks empty',
            'value': floor, 'unit': '% of a core',
            'goal': f'robot <= {bench_robot.GOAL_PERCENT:g} %',
            'met': bool(floor <= bench_robot.GOAL_PERCENT),
            'note': f'the real robot in the same run {robot:.2f} % (floor / robot = '
                    f'{floor / robot:.2f}); {subs} subscriptions, {messages:.0f} messages/s '
                    f'published; load average {result["mirror"]["load"][0]:.1f} / '
                    f'{result["robot"]["load"][0]:.1f}'})
        print(f'{kind}: robot {robot:.2f} %, mirror (floor) {floor:.2f} % of a core; '
              f'load {result["robot"]["load"][0]:.2f} / {result["mirror"]["load"][0]:.2f}',
              flush=True)
        for topic, rate in sorted(result['plan']['rates'].items()):
            print(f'  publishes {topic}: {rate:.1f} Hz')
    return rows


def main() -> int:
    """Run the benchmark, or one of its children (survey, mirror)."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--survey')
    parser.add_argument('--mirror')
    parser.add_argument('--window', type=float, default=bench_robot.WINDOW)
    parser.add_argument('--executor', choices=('events', 'single', 'both'), default='both')
    args = parser.parse_args()
    if args.survey:
        return survey(args.survey)
    if args.mirror:
        return mirror(args.mirror)
    kinds = ('events', 'single') if args.executor == 'both' else (args.executor,)
    run(args.window, kinds)
    return 0


if __name__ == '__main__':
    sys.exit(main())
