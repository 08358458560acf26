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
A lighter single-threaded executor: rarely-used entities are not waited on at every wake.

rclpy's executor rebuilds its wait set from every entity of every node at each wake-up, in
Python. A robot process (five nodes) holds about 60 QoS event handlers (every publisher and
subscription gets rclpy's default incompatible-QoS / incompatible-type handlers) and 35
parameter services, against some 16 subscriptions and 6 timers that do the work: profiled,
most of its CPU time went into putting the event handlers in the wait set and checking them,
about 200 times a second (docs/performance.md).

:class:`LeanExecutor` (a :class:`~region_tracking.nodes.guard.GuardedExecutor`, so failing
callbacks stay logged and skipped) waits on QoS event handlers at most every
``event_period`` s (default 1 s) and on services at most every ``service_period`` s
(default 0.1 s), at the next wake-up after that time. Nothing is lost: a pending event or
request stays in its queue until the next wait that includes it; a warning about an
incompatible QoS comes up to a second later, a parameter service call answers up to
``service_period`` later. Every node of this package has a timer of at least 1 Hz, so the
wake-ups come. Subscriptions, timers, guard conditions, clients and any other waitable are
waited on as before.
"""

from __future__ import annotations

import time
from typing import Callable

from rclpy.event_handler import EventHandler
from rclpy.service import Service
from region_tracking.nodes.guard import GuardedExecutor

#: Default period of the QoS event handlers in the wait set, s.
EVENT_PERIOD = 1.0
#: Default period of the services in the wait set, s.
SERVICE_PERIOD = 0.1


class LeanExecutor(GuardedExecutor):
    """GuardedExecutor that waits on QoS events and services only every so often."""

    def __init__(self, *, context=None, period: float = 5.0,
                 event_period: float = EVENT_PERIOD, service_period: float = SERVICE_PERIOD,
                 clock: Callable[[], float] = time.monotonic) -> None:
        """Build the executor; periods of 0 wait on those entities at every wake as rclpy."""
        super().__init__(context=context, period=period)
        self.event_period = event_period
        self.service_period = service_period
        self._monotonic = clock
        self._next_events = 0.0
        self._next_services = 0.0
        self._with_events = True
        self._with_services = True

    def _wait_for_ready_callbacks(self, *args, **kwargs):
        # A new generator per wake-up: decide here which rare entities join this wait.
        now = self._monotonic()
        self._with_events = now >= self._next_events
        if self._with_events:
            self._next_events = now + self.event_period
        self._with_services = now >= self._next_services
        if self._with_services:
            self._next_services = now + self.service_period
        yield from super()._wait_for_ready_callbacks(*args, **kwargs)

    def can_execute(self, entity) -> bool:
        """Return False for QoS event handlers and services between their polls."""
        kind = type(entity)
        if kind is EventHandler and not self._with_events:
            return False
        if kind is Service and not self._with_services:
            return False
        return super().can_execute(entity)
