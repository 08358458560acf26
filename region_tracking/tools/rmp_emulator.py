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
An emulated Segway RMP on a serial pty or a python-can bus, for tests and robot-less work.

    rmp_emulator [--interface serial] [--link /tmp/ttyRMP]      # prints the pty's tty path
    rmp_emulator --interface can --can-interface udp_multicast [--can-channel 239.74.163.2]

Serial: creates a pseudo-terminal, prints ``RMP emulator ready on serial <tty path>`` and,
with --link, makes a symlink to it (so a driver can keep one port path across restarts).
Point the driver at it with ``-p port:=<path>``. CAN: joins the bus (udp_multicast works
across processes; virtual only within one). Either way it parses 0x0413/0x0412, integrates
the kinematics, streams the status cycle at --rate Hz and enforces the ~0.4 s watchdog
(see region_tracking.sim.rmp_base_model). --garbage-every N injects garbage bytes and a frame
with a bad checksum every N cycles, to exercise a driver's resynchronisation.
"""

from __future__ import annotations

import argparse
import errno
import os
import random
import signal
import sys
import threading
import time
import tty
from typing import Callable, Optional

from region_tracking.core import rmp_protocol as rp
from region_tracking.sim.rmp_base_model import RmpEmulator


class EmulatorServer:
    """Run an :class:`RmpEmulator` against an I/O endpoint at a fixed status rate."""

    description = 'emulator'

    def __init__(self, emulator: RmpEmulator, rate: float = 100.0, garbage_every: int = 0,
                 report: float = 0.0, out: Callable[[str], None] = print, seed: int = 7):
        """Stream at rate Hz; inject garbage every garbage_every cycles (0 = never)."""
        self.emu = emulator
        self.period = 1.0 / rate
        self.garbage_every = garbage_every
        self.report = report
        self.out = out
        self.random = random.Random(seed)
        self.cycles = 0
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    # endpoint hooks
    def read_messages(self) -> list[rp.CanMessage]:
        """Return the messages received since the last call."""
        raise NotImplementedError

    def write_messages(self, msgs: list[rp.CanMessage], garbage: bool) -> None:
        """Send msgs (with injected garbage when garbage is True)."""
        raise NotImplementedError

    def close(self) -> None:
        """Release the endpoint."""

    # loop
    def run(self) -> None:
        """Serve until stop() (or SIGINT in the console script)."""
        start = time.monotonic()
        next_tick = start
        next_report = start + self.report if self.report > 0 else None
        try:
            while not self._stop.is_set():
                now = time.monotonic()
                for msg in self.read_messages():
                    self.emu.handle(msg, now - start)
                self.emu.step(now - start)
                if self.emu.powered:
                    self.cycles += 1
                    garbage = bool(self.garbage_every) and self.cycles % self.garbage_every == 0
                    self.write_messages(self.emu.status_cycle(), garbage)
                if next_report is not None and now >= next_report:
                    next_report += self.report
                    self.out(self.state_line())
                next_tick += self.period
                delay = next_tick - time.monotonic()
                if delay < -1.0:
                    next_tick = time.monotonic()
                self._stop.wait(max(0.0, delay))
        finally:
            self.close()

    def state_line(self) -> str:
        """One line describing the emulated base now."""
        emu, ev = self.emu, self.emu.events
        return (f'state v={emu.velocity:.3f} w={emu.yaw_rate:.3f} '
                f'cmd_v={emu.commanded[0]:.3f} cmd_w={emu.commanded[1]:.3f} '
                f'commands={ev.commands} configs={ev.config_commands} '
                f'watchdog_trips={ev.watchdog_trips} watchdog={int(emu.watchdog_tripped)} '
                f'mode={rp.MODE_NAMES.get(emu.mode, emu.mode)} cycles={self.cycles}')

    def start(self) -> 'EmulatorServer':
        """Serve in a background thread (for in-process tests)."""
        self._thread = threading.Thread(target=self.run, name='rmp_emulator', daemon=True)
        self._thread.start()
        return self

    def request_stop(self) -> None:
        """Ask the serving loop to end (safe from a signal handler)."""
        self._stop.set()

    def stop(self) -> None:
        """Stop serving and release the endpoint."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)


class PtyEmulator(EmulatorServer):
    """The RMP on the master side of a pseudo-terminal; drivers open :attr:`path`."""

    def __init__(self, emulator: RmpEmulator, link: Optional[str] = None, **kwargs):
        """Create the pty (raw mode) and, with link, a symlink to its slave path."""
        super().__init__(emulator, **kwargs)
        self.master, self._slave = os.openpty()
        tty.setraw(self._slave)
        os.set_blocking(self.master, False)
        self.tty_path = os.ttyname(self._slave)
        self.link = link
        if link:
            if os.path.islink(link):
                os.unlink(link)
            os.symlink(self.tty_path, link)
        self.path = link or self.tty_path
        self.description = f'serial {self.tty_path}' + (f' (link {link})' if link else '')
        self.reader = rp.FrameReader('from_host')
        self.dropped_bytes = 0

    def read_messages(self) -> list[rp.CanMessage]:
        """Read the host's frames from the pty master."""
        chunks = []
        while True:
            try:
                data = os.read(self.master, 4096)
            except BlockingIOError:
                break
            except OSError as error:
                if error.errno == errno.EIO:  # no process has the slave open
                    break
                raise
            if not data:
                break
            chunks.append(data)
        return self.reader.feed(b''.join(chunks)) if chunks else []

    def write_messages(self, msgs: list[rp.CanMessage], garbage: bool) -> None:
        """Write the RMP's frames (and garbage) to the pty master; drop what does not fit."""
        data = rp.frames_from_rmp(msgs)
        if garbage:
            bad = bytearray(rp.encode_rmp_frame(msgs[1]))
            bad[17] ^= 0x5A
            noise = bytes(self.random.randrange(256) for _ in range(self.random.randrange(1, 40)))
            data = noise + bytes(bad) + b'\xf0' + data
        try:
            written = os.write(self.master, data)
        except BlockingIOError:
            written = 0
        except OSError as error:
            if error.errno != errno.EIO:
                raise
            written = 0
        self.dropped_bytes += len(data) - written

    def close(self) -> None:
        """Remove the link and close both ends of the pty."""
        if self.link and os.path.islink(self.link):
            try:
                os.unlink(self.link)
            except OSError:
                pass
        for fd in (self.master, self._slave):
            try:
                os.close(fd)
            except OSError:
                pass


class CanEmulator(EmulatorServer):
    """The RMP on a python-can bus (udp_multicast across processes, virtual in-process)."""

    def __init__(self, emulator: RmpEmulator, interface: str = 'udp_multicast',
                 channel: Optional[str] = None, bus_kwargs: Optional[dict] = None, **kwargs):
        """Join the bus interface/channel (channel None = the interface's default)."""
        import can
        super().__init__(emulator, **kwargs)
        self._can = can
        options = dict(bus_kwargs or {})
        if channel is None and interface == 'udp_multicast':
            from can.interfaces.udp_multicast import UdpMulticastBus
            channel = UdpMulticastBus.DEFAULT_GROUP_IPv4
        self.bus = can.Bus(interface=interface, channel=channel, **options)
        self.description = f'CAN {interface}:{channel}'

    def read_messages(self) -> list[rp.CanMessage]:
        """Drain the bus; keep standard-id 8-byte data frames."""
        out: list[rp.CanMessage] = []
        while True:
            frame = self.bus.recv(0.0)
            if frame is None:
                return out
            if (not frame.is_extended_id and not frame.is_error_frame
                    and len(frame.data) == 8):
                out.append(rp.CanMessage(frame.arbitration_id, bytes(frame.data)))

    def write_messages(self, msgs: list[rp.CanMessage], garbage: bool) -> None:
        """Send the cycle; with garbage, first a short frame and an unknown id."""
        can = self._can
        if garbage:
            self.bus.send(can.Message(arbitration_id=0x0401, data=b'\x01\x02\x03',
                                      is_extended_id=False))
            self.bus.send(can.Message(arbitration_id=0x0123, data=bytes(8),
                                      is_extended_id=False))
        for msg in msgs:
            self.bus.send(can.Message(arbitration_id=msg.can_id, data=msg.data,
                                      is_extended_id=False))

    def close(self) -> None:
        """Leave the bus."""
        try:
            self.bus.shutdown()
        except Exception:  # noqa: B902 - closing is best effort
            pass


def build_parser() -> argparse.ArgumentParser:
    """Command-line options."""
    parser = argparse.ArgumentParser(prog='rmp_emulator', description=__doc__.splitlines()[1])
    parser.add_argument('--interface', choices=['serial', 'can'], default='serial')
    parser.add_argument('--link', default='', help='serial: symlink to the pty slave')
    parser.add_argument('--can-interface', default='udp_multicast',
                        help='python-can interface (udp_multicast, virtual, socketcan, ...)')
    parser.add_argument('--can-channel', default=None,
                        help='python-can channel (default: the interface default)')
    parser.add_argument('--can-port', type=int, default=0,
                        help='udp_multicast: UDP port (0 = python-can default)')
    parser.add_argument('--rmp-type', choices=sorted(rp.RMP_TYPES), default=rp.DEFAULT_RMP_TYPE)
    parser.add_argument('--rate', type=float, default=100.0, help='status cycles per second')
    parser.add_argument('--watchdog', type=float, default=0.4, help='hardware watchdog, s')
    parser.add_argument('--mode', choices=['disabled', 'tractor', 'balance'], default='tractor')
    parser.add_argument('--initial-counts', type=int, default=0,
                        help='start value of the int32 integrators (to test wrap-around)')
    parser.add_argument('--garbage-every', type=int, default=0,
                        help='inject garbage every N cycles (0 = never)')
    parser.add_argument('--report', type=float, default=0.0,
                        help='print a state line every REPORT s (0 = never)')
    parser.add_argument('--duration', type=float, default=0.0, help='exit after s (0 = never)')
    return parser


def main(argv: Optional[list] = None) -> int:
    """Run the emulator until SIGINT/SIGTERM (or --duration)."""
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    if args.rate <= 0 or args.watchdog <= 0:
        print('rmp_emulator: --rate and --watchdog must be positive', file=sys.stderr)
        return 2
    start = time.monotonic()

    def out(text: str) -> None:
        print(f'[{time.monotonic() - start:8.3f}] {text}', flush=True)

    emu = RmpEmulator(rp.rmp_type(args.rmp_type), watchdog=args.watchdog,
                      initial_counts=args.initial_counts, mode=args.mode, log=out)
    common = {'rate': args.rate, 'garbage_every': args.garbage_every, 'report': args.report,
              'out': out}
    try:
        if args.interface == 'serial':
            server: EmulatorServer = PtyEmulator(emu, link=args.link or None, **common)
        else:
            kwargs = {'port': args.can_port} if args.can_port else {}
            server = CanEmulator(emu, args.can_interface, args.can_channel, kwargs, **common)
    except Exception as error:  # noqa: B902 - report any set-up failure plainly
        print(f'rmp_emulator: cannot start: {error}', file=sys.stderr)
        return 1

    def on_signal(signum, frame):
        server.request_stop()

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    if args.duration > 0:
        timer = threading.Timer(args.duration, server.request_stop)
        timer.daemon = True
        timer.start()
    out(f'RMP emulator ({args.rmp_type}) ready on {server.description}')
    if isinstance(server, PtyEmulator):
        print(server.path, flush=True)
    server.run()
    out('RMP emulator stopped')
    return 0


if __name__ == '__main__':
    sys.exit(main())
