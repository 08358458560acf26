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
Same-process delivery: a message reaches the subscribers in its own process as it is.

rclpy has no intra-process transport: in a `robot` process the localizer's odometry/filtered
(20 Hz) went out through DDS and came back three times, and each take built the Odometry
anew in Python (~140 us each with rclpy 7.1, more than the callbacks that read it). A
:class:`SharedPublisher` serializes a message once, publishes those bytes (the public
``Publisher.publish(bytes)``) and then calls the callbacks of the subscriptions made with
:func:`create_subscription` in the same process on the same resolved topic with the message
object itself. Each such subscription still is a DDS subscription (``raw=True``), so the
graph, the QoS and messages from publishers elsewhere are as before: a payload it was handed
in-process comes back through DDS as the same bytes and is dropped there undeserialized;
any other payload is deserialized and handled as usual.

Rules: a message must not be changed after it was published (subscribers may keep it); a
subscription is shared only when it is created after the publisher, with a compatible QoS
and durability volatile (a transient-local one must get what was published before it
came); the subscriber's callback runs inside the publisher's ``publish`` call, guarded as
any callback of its node (nodes/guard.py).
"""

from __future__ import annotations

from collections import deque
from typing import Callable, Optional
import weakref

from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, qos_check_compatible, QoSCompatibility, QoSProfile
from rclpy.serialization import deserialize_message, serialize_message
from rclpy.subscription import Subscription
from region_tracking.nodes.guard import GuardedNode
from region_tracking.nodes.throttle import ThrottledWarnings

#: Payloads handed in-process that a subscription remembers until their DDS copy comes
#: (best effort may lose copies: the oldest are forgotten).
REMEMBERED = 16


class _LocalSubscriber:
    """One subscription's in-process side: its guarded callback and the bytes it was given."""

    def __init__(self, node: Node, topic: str, callback: Callable) -> None:
        self.node = node
        self.topic = topic
        self.callback = callback
        self.handed: deque = deque(maxlen=REMEMBERED)
        self.subscription: Optional[Subscription] = None
        self._warn = ThrottledWarnings(node.get_logger())

    def alive(self) -> bool:
        return self.subscription is not None and self.subscription in self.node.subscriptions

    def from_dds(self, data: bytes, msg_type) -> None:
        """Handle a payload from DDS: drop the copy of one handed in-process, else use it."""
        try:
            self.handed.remove(data)
            return
        except ValueError:
            pass
        try:
            msg = deserialize_message(data, msg_type)
        except RuntimeError as error:   # rclpy's RMWError: not a CDR message of this type
            self._warn(f'{self.topic}: a message that is not a {msg_type.__name__} '
                       f'({len(data)} bytes): dropped ({str(error).split(",")[0]})')
            return
        self.callback(msg)


class SharedPublisher:
    """A publisher whose messages reach the process's own subscribers without DDS."""

    def __init__(self, node: Node, msg_type, topic: str, qos_profile: QoSProfile) -> None:
        self.node = node
        self.msg_type = msg_type
        self.qos_profile = qos_profile
        self.publisher: Publisher = node.create_publisher(msg_type, topic, qos_profile)
        self.topic_name = self.publisher.topic_name
        self.subscribers: list[_LocalSubscriber] = []
        key = (self.topic_name, msg_type)
        if key not in _SHARED or not _SHARED[key].alive():
            _SHARED[key] = self

    def alive(self) -> bool:
        return self.publisher in self.node.publishers

    def publish(self, msg) -> None:
        """Publish msg through DDS and hand it to this process's subscribers of the topic."""
        if not self.subscribers:
            self.publisher.publish(msg)
            return
        subscribers = [s for s in self.subscribers if s.alive()]
        self.subscribers = subscribers
        data = serialize_message(msg)
        # Remembered even where no DDS copy comes back (nodes/local_endpoints.py): were the
        # Fast DDS property ignored, the copies would still be dropped, never handled twice.
        for subscriber in subscribers:
            subscriber.handed.append(data)
        self.publisher.publish(data)
        for subscriber in subscribers:
            subscriber.callback(msg)

    def get_subscription_count(self) -> int:
        """Return the DDS subscription count (the process's own subscribers included)."""
        return self.publisher.get_subscription_count()


#: (resolved topic, message type) -> the process's first live SharedPublisher of it.
_SHARED: dict[tuple, SharedPublisher] = {}
#: The DDS subscriptions that a SharedPublisher of this process feeds in-process.
_SHARED_SUBSCRIPTIONS: weakref.WeakSet = weakref.WeakSet()


def is_shared(subscription: Subscription) -> bool:
    """Return True for a subscription that gets this process's messages in-process."""
    return subscription in _SHARED_SUBSCRIPTIONS


def create_publisher(node: Node, msg_type, topic: str,
                     qos_profile: QoSProfile) -> SharedPublisher:
    """Return a publisher whose messages reach same-process subscribers directly."""
    return SharedPublisher(node, msg_type, topic, qos_profile)


def shared_publisher_of(node: Node, msg_type, topic: str,
                        qos_profile: QoSProfile) -> Optional[SharedPublisher]:
    """Return the process's SharedPublisher this subscription may share, or None."""
    shared = _SHARED.get((node.resolve_topic_name(topic), msg_type))
    if shared is None or not shared.alive() or shared.node.context is not node.context:
        return None
    if qos_profile.durability != DurabilityPolicy.VOLATILE:
        return None
    if qos_check_compatible(shared.qos_profile, qos_profile)[0] == QoSCompatibility.ERROR:
        return None   # (a WARNING: some policy is system default, as DDS decides then)
    return shared


def create_subscription(node: GuardedNode, msg_type, topic: str, callback: Callable,
                        qos_profile: QoSProfile) -> Subscription:
    """
    Subscribe as ``node.create_subscription`` does, in-process where the publisher is here.

    callback takes the message only. Without a SharedPublisher of the topic in this process
    (the node runs alone, or the publisher is elsewhere) it is a plain subscription.
    """
    shared = shared_publisher_of(node, msg_type, topic, qos_profile)
    if shared is None:
        return node.create_subscription(msg_type, topic, callback, qos_profile)
    local = _LocalSubscriber(node, topic, node.guard_callback(callback, f'subscription {topic}'))
    local.subscription = node.create_subscription(
        msg_type, topic, lambda data: local.from_dds(data, msg_type), qos_profile, raw=True)
    shared.subscribers.append(local)
    _SHARED_SUBSCRIPTIONS.add(local.subscription)
    return local.subscription
