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

"""RMP over CAN (500 kbit/s, 11-bit ids) with python-can: socketcan on robots, others to test."""

from __future__ import annotations

from typing import Optional

import can
from region_tracking.core.rmp_protocol import CanMessage
from region_tracking.drivers.transport import RmpTransport, TransportError


class CanTransport(RmpTransport):
    """CAN messages on a python-can bus (socketcan, udp_multicast, virtual, ...)."""

    def __init__(self, interface: str = 'socketcan', channel: str = 'can0',
                 bitrate: int = 500000, **bus_kwargs):
        """Use python-can interface/channel; bus_kwargs go to can.Bus (e.g. port=...)."""
        self.interface = interface
        self.channel = channel
        self.bitrate = bitrate
        self.bus_kwargs = bus_kwargs
        self.description = f'CAN {interface}:{channel} @ {bitrate} bit/s'
        self._bus: Optional[can.BusABC] = None
        self._counts = {'frames': 0, 'ignored': 0, 'bad_frames': 0}

    def connect(self) -> None:
        """Open the bus; raise TransportError if the interface or channel is unavailable."""
        self.close()
        kwargs = dict(self.bus_kwargs)
        if self.interface not in ('virtual', 'udp_multicast'):
            kwargs.setdefault('bitrate', self.bitrate)
        try:
            self._bus = can.Bus(interface=self.interface, channel=self.channel, **kwargs)
        except (can.CanError, OSError, ValueError, ImportError, TypeError) as error:
            self._bus = None
            raise TransportError(f'{self.description} unavailable: {error}') from error

    def close(self) -> None:
        """Shut the bus down."""
        bus, self._bus = self._bus, None
        if bus is not None:
            try:
                bus.shutdown()
            except (can.CanError, OSError):
                pass

    @property
    def is_open(self) -> bool:
        """Return True while the bus is open."""
        return self._bus is not None

    def send(self, msg: CanMessage) -> None:
        """Send one standard-id data frame."""
        bus = self._bus
        if bus is None:
            raise TransportError(f'{self.description} is not open')
        try:
            bus.send(can.Message(arbitration_id=msg.can_id, data=msg.data,
                                 is_extended_id=False), timeout=0.1)
        except (can.CanError, OSError, ValueError) as error:
            raise TransportError(f'{self.description} lost on send: {error}') from error

    def receive(self, timeout: float) -> list[CanMessage]:
        """Wait up to timeout for a message, then drain what is queued."""
        bus = self._bus
        if bus is None:
            raise TransportError(f'{self.description} is not open')
        out: list[CanMessage] = []
        try:
            frame = bus.recv(timeout)
            while frame is not None and len(out) < 256:
                self._take(frame, out)
                frame = bus.recv(0.0)
        except (can.CanError, OSError, ValueError) as error:
            raise TransportError(f'{self.description} lost on receive: {error}') from error
        return out

    def _take(self, frame: can.Message, out: list) -> None:
        if frame.is_error_frame or frame.is_remote_frame or frame.is_extended_id:
            self._counts['ignored'] += 1
        elif frame.dlc != 8 or len(frame.data) != 8:
            self._counts['bad_frames'] += 1
        else:
            self._counts['frames'] += 1
            out.append(CanMessage(frame.arbitration_id, bytes(frame.data)))

    def stats(self) -> dict:
        """Message counters."""
        return dict(self._counts)
