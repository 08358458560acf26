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
Probe: the same-process transport (runtime/same_process.py) over real DDS.

    probe_same_process.py deliver EXECUTOR   # events | single | multi
    probe_same_process.py groups             # on a MultiThreadedExecutor
    probe_same_process.py refuse at_start|later
    probe_same_process.py remote             # a publisher in another process

``deliver``: made as `robot` makes it (the property asked, the transport's mode from the
probe pair); node 'pub' publishes odometry/filtered, 'near' and 'failing' subscribe through
the transport, 'early' before the publisher existed, 'plain' (a plain rclpy Node) without
it; a transient-local pair, a QoS-incompatible pair, a remote publisher ('remote' process).
``groups``: a node's subscription callback and its own timer, on a MultiThreadedExecutor,
in a mutually exclusive group and (control) in a reentrant one. ``refuse``: spin_nodes stops
on a pair the transport does not carry. Prints 'RESULT {json}'.
"""

import json
import os
import sys
import threading
import time

from nav_msgs.msg import Odometry
import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import get_rmw_implementation_identifier

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from region_tracking.nodes.robot import make_transport  # noqa: E402, I100
from region_tracking.ros.guarded_node import GuardedNode  # noqa: E402
from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS  # noqa: E402
from region_tracking.runtime import local_endpoints  # noqa: E402
from region_tracking.runtime.executor import make_executor  # noqa: E402
from region_tracking.runtime.same_process import SameProcessTransport  # noqa: E402

DURABLE = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
BEST_EFFORT = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
TOPIC = 'odometry/filtered'


def odometry(x: float) -> Odometry:
    msg = Odometry()
    msg.header.frame_id = 'map'
    msg.pose.pose.position.x = x
    return msg


def executor_of(kind: str):
    if kind == 'events':
        return make_executor()
    return SingleThreadedExecutor() if kind == 'single' else MultiThreadedExecutor()


def spin(executor, seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)


def deliver(kind: str) -> dict:
    """Everything a robot process's pairs meet, on one executor kind."""
    not_asked = local_endpoints.reason_not_to_ask(get_rmw_implementation_identifier())
    with local_endpoints.asked(not_asked is None):
        first = GuardedNode('first')
    env_left = os.environ.get(local_endpoints.PROFILES_ENV)
    transport = make_transport(first)
    made = {'same_process': transport}
    pub_node, near, failing, early = (GuardedNode(name, **made)
                                      for name in ('pub', 'near', 'failing', 'early'))
    plain = Node('plain')
    seen: dict[str, list] = {k: [] for k in ('near', 'failing', 'early', 'plain', 'latched',
                                             'late_latched', 'strict')}
    in_publish: list = []
    same_object: list = []
    sent: list = []

    def record(name):
        return lambda msg: seen[name].append(msg.pose.pose.position.x)

    early.create_subscription(Odometry, TOPIC, record('early'), SENSOR_QOS)
    publisher = pub_node.create_publisher(Odometry, TOPIC, RELIABLE_QOS)

    def on_near(msg):
        seen['near'].append(msg.pose.pose.position.x)
        if msg.pose.pose.position.x != 10.0:      # not the remote's
            same_object.append(bool(sent) and msg is sent[-1])

    def on_failing(msg):
        seen['failing'].append(msg.pose.pose.position.x)
        raise RuntimeError('a consumer that fails')

    near_sub = near.create_subscription(Odometry, TOPIC, on_near, SENSOR_QOS)
    failing.create_subscription(Odometry, TOPIC, on_failing, SENSOR_QOS)
    plain.create_subscription(Odometry, TOPIC, record('plain'), SENSOR_QOS)
    latched = pub_node.create_publisher(Odometry, 'latched', DURABLE)
    latched.publish(odometry(-1.0))      # before anybody subscribes, before the executor
    early.create_subscription(Odometry, 'latched', record('latched'), DURABLE)
    loose = pub_node.create_publisher(Odometry, 'loose', BEST_EFFORT)
    early.create_subscription(Odometry, 'loose', record('strict'), RELIABLE_QOS)
    nodes = [first, pub_node, near, failing, early, plain]
    executor = executor_of(kind)
    for node in nodes:
        executor.add_node(node)
    transport.attach(executor)
    result = {'in_process': transport.in_process, 'env_left': env_left,
              'unshared': transport.unshared_pairs(nodes)}
    # the remote publisher's process, discovered (it publishes 10.0 every 0.2 s)
    end = time.monotonic() + 30
    while plain.count_publishers('/' + TOPIC) < 2 and time.monotonic() < end:
        spin(executor, 0.1)
    spin(executor, 1.0)
    result['remote_seen'] = {k: 10.0 in seen[k] for k in ('near', 'early', 'plain')}
    for k in seen:
        seen[k] = [x for x in seen[k] if x != 10.0]   # the remote's from here on ignored
    for x in (1.0, 2.0, 3.0):
        sent.append(odometry(x))
        publisher.publish(sent[-1])
        in_publish.append([x for x in seen['near'] if x != 10.0])   # nothing inside publish()
        loose.publish(odometry(x))
        spin(executor, 0.3)
    late = early.create_subscription(Odometry, 'latched', record('late_latched'), DURABLE)
    spin(executor, 0.5)
    near.destroy_subscription(near_sub)
    publisher.publish(odometry(4.0))
    spin(executor, 0.5)
    near.create_subscription(Odometry, TOPIC, on_near, SENSOR_QOS)
    sent.append(odometry(5.0))
    publisher.publish(sent[-1])
    spin(executor, 0.5)
    early.destroy_subscription(late)
    local = {k: [x for x in v if x != 10.0] for k, v in seen.items()}
    result.update(seen=local, in_publish=in_publish, same_object=same_object)
    transport.detach()
    executor.shutdown()
    executor = None      # dropped before the nodes (runtime/teardown.py)
    for node in nodes:
        node.destroy_node()
    return result


def groups() -> dict:
    """Count overlaps of a subscription callback with its node's timer (MultiThreaded)."""
    transport = SameProcessTransport(in_process=True)
    source = GuardedNode('source', same_process=transport)
    publisher = source.create_publisher(Odometry, TOPIC, RELIABLE_QOS)
    out = {}
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(source)
    transport.attach(executor)
    for label, group in (('exclusive', None), ('reentrant', ReentrantCallbackGroup())):
        consumer = GuardedNode(f'consumer_{label}', same_process=transport)
        delivered = threading.Event()
        state = {'overlaps': 0, 'calls': 0, 'threads': set()}
        busy = threading.Event()

        def on_timer(delivered=delivered, busy=busy):
            busy.set()
            publisher.publish(odometry(1.0))
            delivered.wait(1.0)      # a concurrent delivery can end this wait early
            busy.clear()

        def on_odometry(msg, busy=busy, delivered=delivered, state=state):
            state['calls'] += 1
            state['threads'].add(threading.current_thread().name)
            if busy.is_set():
                state['overlaps'] += 1
            delivered.set()

        kwargs = {} if group is None else {'callback_group': group}
        timer = consumer.create_timer(0.3, on_timer, **kwargs)
        consumer.create_subscription(Odometry, TOPIC, on_odometry, SENSOR_QOS, **kwargs)
        executor.add_node(consumer)
        end = time.monotonic() + 20
        while state['calls'] < 3 and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.1)
        consumer.destroy_timer(timer)
        out[label] = {'calls': state['calls'], 'overlaps': state['overlaps'],
                      'in_main_thread': 'MainThread' in state['threads']}
        executor.remove_node(consumer)
        consumer.destroy_node()
    transport.detach()
    executor.shutdown()
    executor = None
    source.destroy_node()
    return out


def refuse(later: bool) -> dict:
    """spin_nodes with a pair the transport does not carry: at the start, or made later."""
    from region_tracking.runtime.spin import spin_nodes
    from region_tracking.runtime.stop import StopRequest
    transport = SameProcessTransport(in_process=True)
    source = GuardedNode('source', same_process=transport)
    source.create_publisher(Odometry, TOPIC, RELIABLE_QOS)
    plain = Node('plain')
    if later:
        made = []

        def subscribe_later():
            if not made:
                made.append(plain.create_subscription(Odometry, TOPIC, lambda m: None, 1))
        source.create_timer(1.0, subscribe_later)
    else:
        plain.create_subscription(Odometry, TOPIC, lambda m: None, 1)
    stop = StopRequest(deadline=False)
    started = time.monotonic()
    spin_nodes([source, plain], stop, slices=True, transport=transport,
               done=lambda: time.monotonic() - started > 20)
    return {'refused': transport.refused, 'seconds': time.monotonic() - started}


def remote() -> int:
    node = Node('remote')
    publisher = node.create_publisher(Odometry, TOPIC, RELIABLE_QOS)
    node.create_timer(0.2, lambda: publisher.publish(odometry(10.0)))
    print('remote publishing', flush=True)
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    return 0


def main() -> int:
    mode = sys.argv[1]
    if mode == 'remote':
        rclpy.init()
        return remote()
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    if mode == 'deliver':
        result = deliver(sys.argv[2])
    elif mode == 'refuse':
        result = refuse(sys.argv[2] == 'later')
    else:
        result = groups()
    print('RESULT ' + json.dumps(result), flush=True)
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
