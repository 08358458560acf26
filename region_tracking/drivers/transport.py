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
The one small interface every RMP transport implements, and the reconnect back-off.

A transport moves :class:`~region_tracking.core.rmp_protocol.CanMessage` values to and from
the base. Failures are :class:`TransportError` (with a message a person can act on); a
transport never raises anything else out of open/send/receive.
"""

from __future__ import annotations

import abc

from region_tracking.core.rmp_protocol import CanMessage


class TransportError(OSError):
    """The transport is unavailable or was lost."""


class RmpTransport(abc.ABC):
    """Move CAN messages to and from an RMP."""

    #: A human-readable name of the endpoint, e.g. 'serial /dev/ttyUSB0 @ 460800'.
    description: str = 'rmp transport'

    @abc.abstractmethod
    def connect(self) -> None:
        """Open the link; raise TransportError when the device is unavailable."""

    @abc.abstractmethod
    def close(self) -> None:
        """Close the link (never raises)."""

    @property
    @abc.abstractmethod
    def is_open(self) -> bool:
        """Return True while the link is open."""

    @abc.abstractmethod
    def send(self, msg: CanMessage) -> None:
        """Send one message; raise TransportError when the link is lost."""

    @abc.abstractmethod
    def receive(self, timeout: float) -> list[CanMessage]:
        """Wait up to timeout seconds; return the messages received (may be empty)."""

    def stats(self) -> dict:
        """Counters of the link (frames, bad checksums, ...)."""
        return {}


class Backoff:
    """Exponential back-off between reconnect attempts: initial, x factor, up to maximum."""

    def __init__(self, initial: float = 0.5, maximum: float = 5.0, factor: float = 2.0):
        """Delays start at initial seconds and grow by factor up to maximum."""
        if not (0.0 < initial <= maximum and factor >= 1.0):
            raise ValueError('need 0 < initial <= maximum and factor >= 1')
        self.initial = initial
        self.maximum = maximum
        self.factor = factor
        self._next = initial

    def next_delay(self) -> float:
        """Return the delay to wait now and grow the following one."""
        delay = self._next
        self._next = min(self.maximum, self._next * self.factor)
        return delay

    def reset(self) -> None:
        """Start again from the initial delay (after a successful connection)."""
        self._next = self.initial
