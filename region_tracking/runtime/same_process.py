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
The same-process transport: a process that composes nodes hands their messages over itself.

rclpy has no intra-process transport. A process that runs several nodes (``robot``) makes
one :class:`SameProcessTransport` and gives it to each node it builds
(``same_process=transport``); a :class:`~region_tracking.ros.guarded_node.GuardedNode` then
creates every publisher and subscription through it. A node built without one (``ros2 run``
of a single node, a user's own script) has plain rclpy publishers and subscriptions.

The transport has two modes, fixed when it is made:

- **in-process** (``in_process=True``): the process's own DDS readers and writers do not
  match each other (Fast DDS's ``ignore_local_endpoints``, runtime/local_endpoints.py), so
  DDS carries a message only to other processes, and the transport hands it to this
  process's subscriptions of the same resolved topic and type, as the object itself.
  Exactly one path carries each pair: nothing arrives twice, nothing is compared.
- **pass-through** (``in_process=False``): the process's endpoints match as usual (another
  RMW, a user's own Fast DDS profile): DDS delivers everything and the transport only
  creates plain rclpy entities.

Delivery goes through the executor the process spins (:meth:`~SameProcessTransport.attach`),
never inside ``publish()``: on rclpy's executors (single- or multi-threaded) each
subscription has a guard condition in the subscription's own callback group, so its callback
runs as that node's other callbacks do (a MultiThreadedExecutor keeps a mutually exclusive
group exclusive); on rclpy's C++ EventsExecutor (one thread; it has no guard conditions) an
executor task delivers to every subscription what waits for it, and a publish schedules one
only when none is pending. What is published before the transport is attached waits for it.

DDS rules kept: a subscription gets a message only if its QoS is compatible with the
publisher's, at most its history depth waits for it (keep last; keep all: up to
:data:`KEEP_ALL_LIMIT`), and a transient-local subscription gets what a transient-local
publisher sent before it came (the publisher's depth). A message must not be changed after
it was published (subscribers get the same object and may keep it).

:meth:`SameProcessTransport.unshared_pairs` names any publisher/subscription pair of the
process that does not go through the transport: in-process, such a pair gets nothing.
"""

from __future__ import annotations

from collections import deque
from typing import Any, Callable, Iterable, Optional, Sequence

from rclpy.callback_groups import CallbackGroup
from rclpy.executors import Executor
from rclpy.guard_condition import GuardCondition
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, qos_check_compatible,
                       QoSCompatibility, QoSProfile)
from rclpy.subscription import Subscription

#: The most messages a keep-all subscription holds for delivery.
KEEP_ALL_LIMIT = 1000

Key = tuple[str, Any]


def _depth(qos: QoSProfile) -> int:
    if qos.history == HistoryPolicy.KEEP_ALL:
        return KEEP_ALL_LIMIT
    return max(1, int(qos.depth))


def compatible(publisher_qos: QoSProfile, subscription_qos: QoSProfile) -> bool:
    """Return False where DDS would not match the pair (a WARNING still matches)."""
    return qos_check_compatible(publisher_qos, subscription_qos)[0] != QoSCompatibility.ERROR


class _Subscriber:
    """The in-process side of one subscription: its callback and what waits for it."""

    def __init__(self, node: Node, subscription: Subscription, callback: Callable,
                 qos: QoSProfile, group: CallbackGroup) -> None:
        self.node = node
        self.subscription = subscription
        self.callback = callback
        self.qos = qos
        self.group = group
        self.waiting: deque = deque(maxlen=_depth(qos))
        self.guard: Optional[GuardCondition] = None
        self.closed = False

    def deliver(self) -> None:
        """Call the callback with every message waiting (in the executor, in its group)."""
        while self.waiting and not self.closed:
            self.callback(self.waiting.popleft())


class SameProcessPublisher:
    """A publisher whose messages DDS takes to other processes and the transport to this one."""

    def __init__(self, transport: 'SameProcessTransport', publisher: Publisher,
                 qos: QoSProfile) -> None:
        self._transport = transport
        #: The rclpy publisher underneath (for everything but publish).
        self.publisher = publisher
        self.qos = qos
        self.key: Key = (publisher.topic_name, publisher.msg_type)
        self.history: Optional[deque] = (
            deque(maxlen=_depth(qos)) if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
            else None)

    def publish(self, msg) -> None:
        """Publish msg to other processes through DDS and to this one through the executor."""
        self.publisher.publish(msg)
        if self.history is not None:
            self.history.append(msg)
        self._transport.hand_over(self, msg)

    def __getattr__(self, name: str):
        """Everything else is the rclpy publisher's (topic_name, counts, handle, ...)."""
        return getattr(self.publisher, name)


class SameProcessTransport:
    """The same-process transport of one process (module docstring)."""

    def __init__(self, in_process: bool) -> None:
        self.in_process = in_process
        self._publishers: dict[Key, list[SameProcessPublisher]] = {}
        self._subscribers: dict[Key, list[_Subscriber]] = {}
        self._by_subscription: dict[int, _Subscriber] = {}
        self._executor = None
        self._guarded = False          # the executor has guard conditions (rclpy's own)
        self._task_pending = False
        self._entities: Optional[frozenset] = None   # the entities at the last check
        #: The pairs that made the process refuse to run (exit code 2), if any.
        self.refused: list[str] = []
        #: Nodes whose own pairs are meant to get nothing (radio mode's team participant:
        #: its own reports on the team's shared topic must not come back), by id.
        self._exempt: set[int] = set()

    # --- what a GuardedNode calls -------------------------------------------------------

    def add_publisher(self, publisher: Publisher):
        """Return the publisher to use: in-process a SameProcessPublisher around it."""
        if not self.in_process:
            return publisher
        shared = SameProcessPublisher(self, publisher, publisher.qos_profile)
        self._publishers.setdefault(shared.key, []).append(shared)
        return shared

    def add_subscription(self, node: Node, subscription: Subscription,
                         callback: Callable[[object], None]) -> Subscription:
        """In-process: callback (message only) also gets what this process publishes."""
        if not self.in_process:
            return subscription
        qos = subscription.qos_profile
        subscriber = _Subscriber(node, subscription, callback, qos,
                                 subscription.callback_group)
        key = (subscription.topic_name, subscription.msg_type)
        self._subscribers.setdefault(key, []).append(subscriber)
        self._by_subscription[id(subscription)] = subscriber
        if self._executor is not None:
            self._prepare(subscriber)
        if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL:
            for publisher in self._publishers.get(key, ()):
                if publisher.history and compatible(publisher.qos, qos):
                    subscriber.waiting.extend(publisher.history)
            if subscriber.waiting:
                self._schedule([subscriber])
        return subscription

    def forget_subscription(self, subscription: Subscription) -> None:
        """Stop delivering to a subscription that is being destroyed."""
        subscriber = self._by_subscription.pop(id(subscription), None)
        if subscriber is None:
            return
        subscriber.closed = True
        subscriber.waiting.clear()
        key: Key = (subscription.topic_name, subscription.msg_type)
        self._subscribers[key] = [s for s in self._subscribers.get(key, ())
                                  if s is not subscriber]
        if subscriber.guard is not None:
            subscriber.node.destroy_guard_condition(subscriber.guard)
            subscriber.guard = None

    def forget_publisher(self, publisher) -> None:
        """Forget a publisher that is being destroyed (the rclpy one or its wrapper)."""
        for key, publishers in self._publishers.items():
            self._publishers[key] = [p for p in publishers
                                     if p is not publisher and p.publisher is not publisher]

    def hand_over(self, publisher: SameProcessPublisher, msg) -> None:
        """Queue msg for every compatible subscription of this process, then schedule them."""
        ready = []
        for subscriber in self._subscribers.get(publisher.key, ()):
            if compatible(publisher.qos, subscriber.qos):
                subscriber.waiting.append(msg)
                ready.append(subscriber)
        if ready:
            self._schedule(ready)

    # --- what the process calls ---------------------------------------------------------

    def exempt(self, node: Node) -> None:
        """Leave node's own pairs (publisher and subscription both its) out of the check."""
        self._exempt.add(id(node))

    def attach(self, executor) -> None:
        """Deliver through executor from now on (what waits is scheduled at once)."""
        self._executor = executor
        self._guarded = isinstance(executor, Executor)
        if not self._guarded and not callable(getattr(executor, 'create_task', None)):
            self._executor = None
            raise TypeError(f'{type(executor).__name__} has neither guard conditions nor '
                            'create_task: the same-process transport cannot deliver on it')
        subscribers = list(self._by_subscription.values())
        for subscriber in subscribers:
            self._prepare(subscriber)
        self._schedule([s for s in subscribers if s.waiting])

    def detach(self) -> None:
        """Let go of the executor (before it is dropped, runtime/teardown.py)."""
        for subscriber in self._by_subscription.values():
            if subscriber.guard is not None:
                try:
                    subscriber.node.destroy_guard_condition(subscriber.guard)
                except Exception:  # noqa: B902 - the node may be half destroyed already
                    pass
                subscriber.guard = None
        self._executor = None
        self._task_pending = False

    def unshared_pairs(self, nodes: Iterable[Node]) -> list[str]:
        """
        Return 'topic (type) from node to node' for each pair the transport does not carry.

        In-process such a pair gets nothing (the process's endpoints do not match); in
        pass-through DDS carries every pair, and the list is empty.
        """
        if not self.in_process:
            return []
        nodes = list(nodes)
        shared_publishers = {id(p.publisher) for ps in self._publishers.values() for p in ps}
        # (context, topic, type): nodes of another context (another domain) never pair
        publishers: dict[tuple, list[tuple[Node, bool]]] = {}
        for node in nodes:
            for publisher in node.publishers:
                key: tuple = (id(node.context), publisher.topic_name, publisher.msg_type)
                publishers.setdefault(key, []).append(
                    (node, id(publisher) in shared_publishers))
        pairs = []
        for node in nodes:
            for subscription in node.subscriptions:
                key = (id(node.context), subscription.topic_name, subscription.msg_type)
                shared = id(subscription) in self._by_subscription
                for source, source_shared in publishers.get(key, ()):
                    if source is node and id(node) in self._exempt:
                        continue
                    if not (shared and source_shared):
                        pairs.append(f'{key[1]} ({getattr(key[2], "__name__", key[2])}) '
                                     f'from {source.get_fully_qualified_name()} to '
                                     f'{node.get_fully_qualified_name()}')
        return pairs

    def refuse_unshared(self, nodes: Iterable[Node], logger) -> bool:
        """Log each pair the transport cannot carry (in-process) and return True if any."""
        pairs = self.unshared_pairs(nodes)
        for pair in pairs:
            logger.fatal(f'{pair}: not made through the same-process transport, and the DDS '
                         'endpoints of this process do not match each other, so it would get '
                         'nothing: exiting with code 2 (give the node same_process=, or set '
                         'REGION_TRACKING_MATCH_LOCAL_ENDPOINTS=1)')
        self.refused += pairs
        return bool(pairs)

    def entities_changed(self, nodes: Iterable[Node]) -> bool:
        """Return True if the nodes' publishers and subscriptions changed since last asked."""
        # the entities themselves, not their ids: held, no id is reused by a new one
        entities = frozenset(entity for node in nodes
                             for entity in (*node.publishers, *node.subscriptions))
        changed, self._entities = entities != self._entities, entities
        return changed

    # --- delivery -------------------------------------------------------------------------

    def _prepare(self, subscriber: _Subscriber) -> None:
        if self._guarded and subscriber.guard is None:
            subscriber.guard = subscriber.node.create_guard_condition(
                subscriber.deliver, callback_group=subscriber.group)

    def _schedule(self, subscribers: Sequence[_Subscriber]) -> None:
        executor = self._executor
        if executor is None:
            return                      # delivered once attached
        if self._guarded:
            for subscriber in subscribers:
                if subscriber.guard is not None:
                    subscriber.guard.trigger()
        elif not self._task_pending:
            self._task_pending = True
            executor.create_task(self._deliver_all)

    def _deliver_all(self) -> None:
        """Deliver everything waiting, subscription by subscription (the EventsExecutor's task)."""
        self._task_pending = False
        for subscriber in list(self._by_subscription.values()):
            if subscriber.waiting:
                subscriber.deliver()
