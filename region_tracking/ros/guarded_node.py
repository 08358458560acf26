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
Exception-safe callbacks: a failing callback is logged (throttled) and skipped, never fatal.

rclpy's executors re-raise an exception from any subscription, timer or service callback out
of spin(), which ends the process, and with it every node that shares the executor (the
`robot` executable runs five). Every node of the package is a :class:`GuardedNode`, whose
callbacks are wrapped when they are created: an ``Exception`` from one is logged on the
node's logger as an error (with the traceback the first time, then at most once per
``period`` seconds per callback, with the running count) and the step is skipped: the
message is dropped, the timer tick is lost, a service request gets the empty response.
Subscriptions created later (the planner's per-teammate ones) are covered too; it holds on
any executor.

Not caught: BaseException (KeyboardInterrupt, SystemExit) and any error raised after the
context was shut down, so a normal stop stays a normal stop.

A GuardedNode also creates its publishers and subscriptions without rclpy's default QoS
event handlers (incompatible QoS, incompatible type), unless the caller passes
``event_callbacks`` of its own (the public ``use_default_callbacks=False`` switch). On
rclpy's EventsExecutor each such handler is a middleware listener callback, and destroying
it while the middleware fires it (other participants leaving at the same moment, as when
`ros2 launch` stops a whole team) crashed nodes with SIGSEGV at Ctrl-C (ros2/rclpy#1644,
ros2/rmw_fastrtps#717; docs/reliability.md). ``ros2 topic info -v`` shows a QoS mismatch.
"""

from __future__ import annotations

import inspect
import math
import time
import traceback
from typing import Callable

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node


def describe_entity(entity) -> str:
    """Name a callback's entity for a log line: 'subscription gps/fix', 'timer 0.1 s', ..."""
    kind = type(entity).__name__.lower()
    for attribute in ('topic_name', 'srv_name'):
        name = getattr(entity, attribute, None)
        if name:
            return f'{kind} {name}'
    period = getattr(entity, 'timer_period_ns', None)
    if period is not None:
        return f'{kind} {period / 1e9:g} s'
    return kind


class CallbackFailures:
    """
    Count failing callbacks and log them throttled per callback.

    The first failure of a callback is logged with its traceback; later ones at most once
    per period (steady clock) with the count so far. ``counts`` maps
    (node name, entity description) to the number of failures.
    """

    def __init__(self, period: float = 5.0, clock: Callable[[], float] = time.monotonic):
        self.period = period
        self.clock = clock
        self.counts: dict[tuple[str, str], int] = {}
        self._last: dict[tuple[str, str], float] = {}

    def report(self, error: BaseException, what: str, node=None) -> bool:
        """Count error for callback what (of node); log it unless throttled; True if logged."""
        name = node.get_fully_qualified_name() if node is not None else '?'
        key = (name, what)
        count = self.counts.get(key, 0) + 1
        self.counts[key] = count
        now = self.clock()
        if now - self._last.get(key, -math.inf) < self.period:
            return False
        self._last[key] = now
        text = (f'{what} callback failed, step skipped ({count} failure'
                f'{"s" if count != 1 else ""} so far): {type(error).__name__}: {error}')
        if count == 1:
            text += '\n' + ''.join(traceback.format_exception(
                type(error), error, error.__traceback__)).rstrip()
        if node is not None:
            node.get_logger().error(text)
        else:
            print(f'[ERROR] {text}', flush=True)
        return True


def _takes_message_only(callback: Callable) -> bool:
    """Return True if callback takes one argument (rclpy's MessageOnly subscription)."""
    try:
        inspect.signature(callback).bind(object())
        return True
    except (TypeError, ValueError):
        return False


class GuardedNode(Node):
    """
    A Node whose subscription, timer and service callbacks are guarded at creation.

    The rule of the module docstring, carried by the callbacks themselves, so it holds on any
    executor, rclpy's C++ EventsExecutor included (which calls ``entity.callback`` directly
    and would end spin() on an exception). Subscriptions made
    later (the planner's per-teammate ones) and rclpy's own (/clock for use_sim_time, the
    parameter services) go through the same methods and are guarded too.

    ``same_process``: the :class:`~region_tracking.runtime.same_process.SameProcessTransport`
    of the process that composes this node with others (``robot``); every publisher and
    subscription of the node is then made through it. Without one they are plain rclpy.
    """

    def __init__(self, node_name: str, *, same_process=None, **kwargs) -> None:
        # Set before Node.__init__, which creates the /parameter_events publisher.
        self.same_process = same_process
        super().__init__(node_name, **kwargs)

    def _failures(self) -> CallbackFailures:
        failures = self.__dict__.get('_callback_failures')
        if failures is None:
            failures = self.__dict__['_callback_failures'] = CallbackFailures()
        return failures

    def _report(self, error: Exception, what: str) -> None:
        """Log a failed callback (throttled); re-raise it once the context has shut down."""
        if not self.context.ok():
            raise error   # SIGINT/SIGTERM while it ran: a normal stop
        self._failures().report(error, what, self)

    def _guard(self, callback: Callable, what: str,
               fallback: Callable[..., object] = lambda *args: None) -> Callable:
        """Wrap callback: on an Exception, report it and return fallback(*args) instead."""
        def guarded(*args):
            try:
                return callback(*args)
            except Exception as error:  # noqa: B902 - logged and skipped, see above
                self._report(error, what)
            return fallback(*args)
        setattr(guarded, '__wrapped__', callback)
        return guarded

    def _guard_with_info(self, callback: Callable, what: str) -> Callable:
        """Wrap a (message, message_info) subscription callback with the guard."""
        def guarded(msg, info=None):
            if info is None and isinstance(msg, tuple) and len(msg) == 2:
                # rclpy Jazzy's EventsExecutor passes the (message, info) pair as one argument
                msg, info = msg
            try:
                return callback(msg, info)
            except Exception as error:  # noqa: B902 - logged and skipped, see above
                self._report(error, what)
            return None
        # rclpy picks the callback type from the signature: keep the two-argument one
        setattr(guarded, '__signature__', inspect.signature(callback))
        return guarded

    def guard_callback(self, callback: Callable, what: str) -> Callable:
        """Return callback guarded as this node's callbacks are (for calls made elsewhere)."""
        return self._guard(callback, what)

    def create_subscription(self, msg_type, topic, callback, qos_profile, **kwargs):
        """Create a subscription whose callback is guarded (no default QoS event handlers)."""
        what = f'subscription {topic}'
        message_only = _takes_message_only(callback)
        guarded = (self._guard(callback, what) if message_only
                   else self._guard_with_info(callback, what))
        if kwargs.get('event_callbacks') is None:
            kwargs['event_callbacks'] = SubscriptionEventCallbacks(use_default_callbacks=False)
        subscription = super().create_subscription(msg_type, topic, guarded, qos_profile,
                                                   **kwargs)
        transport = getattr(self, 'same_process', None)
        if transport is not None and not kwargs.get('raw'):
            transport.add_subscription(self, subscription, guarded)
        return subscription

    def create_publisher(self, msg_type, topic, qos_profile, **kwargs):
        """Create a publisher without rclpy's default QoS event handlers (module docstring)."""
        if kwargs.get('event_callbacks') is None:
            kwargs['event_callbacks'] = PublisherEventCallbacks(use_default_callbacks=False)
        publisher = super().create_publisher(msg_type, topic, qos_profile, **kwargs)
        transport = getattr(self, 'same_process', None)
        return publisher if transport is None else transport.add_publisher(publisher)

    def destroy_subscription(self, subscription) -> bool:
        """Destroy a subscription (and its same-process side)."""
        transport = getattr(self, 'same_process', None)
        if transport is not None:
            transport.forget_subscription(subscription)
        return super().destroy_subscription(subscription)

    def destroy_publisher(self, publisher) -> bool:
        """Destroy a publisher, given as made by create_publisher or as the rclpy one."""
        transport = getattr(self, 'same_process', None)
        if transport is not None:
            transport.forget_publisher(publisher)
        return super().destroy_publisher(getattr(publisher, 'publisher', publisher))

    def create_timer(self, timer_period_sec, callback, *args, **kwargs):
        """Create a timer whose callback is guarded."""
        return super().create_timer(
            timer_period_sec, self._guard(callback, f'timer {timer_period_sec:g} s'),
            *args, **kwargs)

    def create_service(self, srv_type, srv_name, callback, **kwargs):
        """Create a service whose callback is guarded: a failed request gets the empty reply."""
        guarded = self._guard(callback, f'service {srv_name}',
                              fallback=lambda request, response: srv_type.Response())
        return super().create_service(srv_type, srv_name, guarded, **kwargs)
