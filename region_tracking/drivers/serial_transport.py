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

"""RMP over RS-232 or the FTDI USB interface (which appears as a serial port), with pyserial."""

from __future__ import annotations

from region_tracking.core.rmp_protocol import (CanMessage, encode_host_frame, FrameReader,
                                               ProtocolError)
from region_tracking.drivers.transport import RmpTransport, TransportError
import serial


class SerialTransport(RmpTransport):
    """18-byte frames over a serial port (460800 baud, 8N1, no flow control)."""

    def __init__(self, port: str = '/dev/ttyUSB0', baud: int = 460800):
        """Use the serial device at port (a path, or any pyserial URL) at baud."""
        self.port = port
        self.baud = baud
        self.description = f'serial {port} @ {baud} baud'
        self.reader = FrameReader('from_rmp')
        self._serial = None

    def connect(self) -> None:
        """Open the port; raise TransportError if it does not exist or cannot be opened."""
        self.close()
        try:
            self._serial = serial.serial_for_url(
                self.port, baudrate=self.baud, bytesize=serial.EIGHTBITS,
                parity=serial.PARITY_NONE, stopbits=serial.STOPBITS_ONE, timeout=0,
                write_timeout=0.5, rtscts=False, dsrdtr=False, xonxoff=False)
        except (serial.SerialException, OSError, ValueError) as error:
            self._serial = None
            raise TransportError(f'{self.description} unavailable: {error}') from error
        self.reader = FrameReader('from_rmp', stats=self.reader.stats)

    def close(self) -> None:
        """Close the port."""
        port, self._serial = self._serial, None
        if port is not None:
            try:
                port.close()
            except (serial.SerialException, OSError):
                pass

    @property
    def is_open(self) -> bool:
        """Return True while the port is open."""
        return self._serial is not None

    def send(self, msg: CanMessage) -> None:
        """Write one host frame."""
        port = self._serial
        if port is None:
            raise TransportError(f'{self.description} is not open')
        try:
            frame = encode_host_frame(msg)
            port.write(frame)
        except ProtocolError as error:
            raise TransportError(f'cannot frame message: {error}') from error
        except (serial.SerialException, OSError) as error:
            raise TransportError(f'{self.description} lost on write: {error}') from error

    def receive(self, timeout: float) -> list[CanMessage]:
        """Read what arrives within timeout seconds and return the valid messages."""
        port = self._serial
        if port is None:
            raise TransportError(f'{self.description} is not open')
        try:
            if port.timeout != timeout:
                port.timeout = timeout
            first = port.read(1)
            data = first + (port.read(port.in_waiting) if first and port.in_waiting else b'')
        except (serial.SerialException, OSError, TypeError) as error:
            raise TransportError(f'{self.description} lost on read: {error}') from error
        return self.reader.feed(data) if data else []

    def stats(self) -> dict:
        """Frame counters of the stream reader."""
        return self.reader.stats.as_dict()
