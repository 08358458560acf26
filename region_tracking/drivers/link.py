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
The RMP link: one I/O thread that connects, reads the status cycle and survives losses.

:class:`RmpLink` owns a transport. Its thread opens it (retrying with exponential back-off
while the device is unavailable), decodes the status cycle and hands each record to a
callback, and treats a read/write error or a silent base (no valid status for
``status_timeout``) as a lost link: it tries a zero command, says so, closes and reconnects.
Commands are sent from any thread with :meth:`RmpLink.send`.
"""

from __future__ import annotations

import threading
import time
from typing import Callable, Optional

from region_tracking.core.rmp_protocol import CanMessage, RmpStatus, StatusDecoder
from region_tracking.drivers.transport import Backoff, RmpTransport, TransportError

#: log(level, text, throttled): level is 'info', 'warn' or 'error'.
LogFn = Callable[[str, str, bool], None]


class RmpLink:
    """Keep a transport to an RMP connected and its status decoded, in a background thread."""

    def __init__(self, transport: RmpTransport, decoder: StatusDecoder,
                 on_status: Callable[[RmpStatus], None], zero_message: CanMessage,
                 log: Optional[LogFn] = None, backoff: Optional[Backoff] = None,
                 status_timeout: float = 1.0, poll: float = 0.05,
                 on_streaming: Optional[Callable[[], None]] = None):
        """
        Link transport; zero_message is what is sent when the link is found lost.

        on_streaming is called (from the link thread) each time status starts to arrive
        after a (re)connection: the moment to (re)send configuration.
        """
        self.transport = transport
        self.decoder = decoder
        self.on_status = on_status
        self.on_streaming = on_streaming or (lambda: None)
        self.zero_message = zero_message
        self.log = log or (lambda level, text, throttled: None)
        self.backoff = backoff or Backoff()
        self.status_timeout = status_timeout
        self.poll = poll
        self.losses = 0
        self.connects = 0
        self.open_failures = 0
        self.sent = 0
        self.last_error = ''
        self.streaming = False
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._send_error: Optional[str] = None
        self._thread: Optional[threading.Thread] = None
        self._last_status = 0.0
        self._opened_at = 0.0

    # -- control ----------------------------------------------------------------------------
    def start(self) -> None:
        """Start the I/O thread."""
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name='rmp_link', daemon=True)
            self._thread.start()

    def stop(self, send_zero: bool = True) -> None:
        """Stop the thread; send a zero command first if the link is open; close."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._thread = None
        with self._lock:
            if send_zero and self.transport.is_open:
                try:
                    self.transport.send(self.zero_message)
                except TransportError:
                    pass
            self.transport.close()
        self.streaming = False

    @property
    def is_open(self) -> bool:
        """Return True while the transport is open (the base may still be silent)."""
        return self.transport.is_open

    def send(self, msg: CanMessage) -> bool:
        """Send msg now; return False (and let the thread reconnect) if it could not go."""
        with self._lock:
            if not self.transport.is_open:
                return False
            try:
                self.transport.send(msg)
            except TransportError as error:
                self._send_error = str(error)
                return False
        self.sent += 1
        return True

    def stats(self) -> dict:
        """Link and transport counters."""
        out = {'open': self.is_open, 'streaming': self.streaming, 'connects': self.connects,
               'losses': self.losses, 'open_failures': self.open_failures,
               'commands_sent': self.sent, 'status_cycles': self.decoder.cycles,
               'incomplete_cycles': self.decoder.incomplete_cycles,
               'last_error': self.last_error}
        out.update(self.transport.stats())
        return out

    # -- thread -----------------------------------------------------------------------------
    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                if not self.transport.is_open:
                    self._connect()
                    continue
                self._service()
            except Exception as error:  # noqa: B902 - the link thread must never die
                self._lose(f'unexpected error: {error!r}')

    def _connect(self) -> None:
        try:
            with self._lock:
                self.transport.connect()
        except TransportError as error:
            self.open_failures += 1
            self.last_error = str(error)
            delay = self.backoff.next_delay()
            first = self.open_failures == 1
            self.log('error' if first else 'warn',
                     f'RMP not reachable: {error}; retrying in {delay:.1f} s', not first)
            self._stop.wait(delay)
            return
        self.connects += 1
        self.open_failures = 0
        self._send_error = None
        now = time.monotonic()
        self._opened_at = now
        self._last_status = now
        self.log('info', f'opened {self.transport.description}; waiting for RMP status', False)

    def _service(self) -> None:
        try:
            msgs = self.transport.receive(self.poll)
        except TransportError as error:
            self._lose(str(error))
            return
        now = time.monotonic()
        for msg in msgs:
            status = self.decoder.feed(msg)
            if status is None:
                continue
            self._last_status = now
            if not self.streaming:
                self.streaming = True
                self.backoff.reset()
                self.log('info', f'RMP status streaming on {self.transport.description}',
                         False)
                self.on_streaming()
            self.on_status(status)
        if self._send_error is not None:
            self._lose(self._send_error)
        elif now - self._last_status > self.status_timeout:
            self._lose(f'no valid RMP status for {now - self._last_status:.1f} s '
                       f'on {self.transport.description}')

    def _lose(self, reason: str) -> None:
        self.losses += 1
        self.last_error = reason
        self.streaming = False
        sent_zero = False
        with self._lock:
            if self.transport.is_open:
                try:
                    self.transport.send(self.zero_message)
                    sent_zero = True
                except TransportError:
                    pass
            self.transport.close()
            self._send_error = None
        delay = self.backoff.next_delay()
        self.log('error', f'RMP link lost: {reason}; zero command '
                 f'{"sent" if sent_zero else "could not be sent"}; '
                 f'reconnecting in {delay:.1f} s', False)
        self._stop.wait(delay)
