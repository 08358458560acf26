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
Benchmarks of the Segway RMP driver stack.

Codec speed, stream-reader throughput, and the command -> status round trip through the
emulator over a real pty.

    python benchmarks/run_all.py --only rmp
"""

import os
import random
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from region_tracking.core import rmp_protocol as rp  # noqa: E402
from region_tracking.drivers.link import RmpLink  # noqa: E402
from region_tracking.drivers.serial_transport import SerialTransport  # noqa: E402
from region_tracking.drivers.transport import Backoff  # noqa: E402
from region_tracking.sim.rmp_base_model import RmpEmulator  # noqa: E402
from region_tracking.tools.rmp_emulator import PtyEmulator  # noqa: E402

RMP200 = rp.rmp_type('rmp200')
LINE_RATE = 460800 / 10.0         # bytes/s of the serial link (8N1)
STREAM_RATE = 100 * 9 * rp.FRAME_LEN   # bytes/s the RMP sends: 9 frames per cycle at 100 Hz


def _rate(fn, seconds=1.5):
    n = 0
    start = time.perf_counter()
    while True:
        fn()
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return n / elapsed


def bench_codec():
    """Command encoding and status decoding rates."""
    cmd = _rate(lambda: rp.encode_host_frame(rp.command_message(0.5, 0.1, RMP200, 10, 16)))
    cycle = rp.encode_status_cycle(RmpEmulator(RMP200).status(), RMP200)
    decoder = rp.StatusDecoder(RMP200)

    def decode():
        for msg in cycle:
            decoder.feed(msg)
    dec = _rate(decode)
    return [
        {'name': 'command frame encode', 'value': cmd, 'unit': 'frames/s', 'goal': '> 1000',
         'met': cmd > 1000, 'note': 'the driver needs 20/s'},
        {'name': 'status cycle decode', 'value': dec, 'unit': 'cycles/s', 'goal': '> 1000',
         'met': dec > 1000, 'note': 'the RMP sends 100/s'},
    ]


def bench_reader():
    """Measure the FrameReader throughput on a realistic stream with 5 % garbage, in 4 KB reads."""
    rng = random.Random(1)
    emu = RmpEmulator(RMP200)
    chunks = []
    for i in range(2000):
        emu.step(i * 0.01)
        data = rp.frames_from_rmp(emu.status_cycle())
        if i % 20 == 0:
            data = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 40))) + data
        chunks.append(data)
    stream = b''.join(chunks)
    reads = [stream[i:i + 4096] for i in range(0, len(stream), 4096)]
    reader = rp.FrameReader()
    start = time.perf_counter()
    frames = 0
    for chunk in reads:
        frames += len(reader.feed(chunk))
    elapsed = time.perf_counter() - start
    throughput = len(stream) / elapsed
    return [
        {'name': 'stream reader throughput', 'value': throughput / 1e6, 'unit': 'MB/s',
         'goal': f'> {LINE_RATE / 1e6:.3f} (460800 baud)', 'met': throughput > LINE_RATE,
         'note': f'{throughput / STREAM_RATE:.0f}x the RMP status stream; {frames} frames, '
                 f'{reader.stats.bad_checksum} bad checksums'},
    ]


def bench_pty_round_trip(samples=40):
    """Command sent -> the RMP's commanded velocity (0x0407) seen, over the pty emulator."""
    server = PtyEmulator(RmpEmulator(RMP200)).start()
    statuses = []
    link = RmpLink(SerialTransport(server.path), rp.StatusDecoder(RMP200), statuses.append,
                   rp.command_message(0.0, 0.0, RMP200), backoff=Backoff(0.1, 0.5))
    latencies = []
    try:
        link.start()
        deadline = time.monotonic() + 20
        while not link.streaming and time.monotonic() < deadline:
            time.sleep(0.01)
        start_cycles, start_t = link.decoder.cycles, time.monotonic()
        for i in range(samples):
            velocity = 0.1 + 0.01 * (i % 20)
            seen = len(statuses)
            sent = time.monotonic()
            link.send(rp.command_message(velocity, 0.0, RMP200))
            while time.monotonic() - sent < 1.0:
                if any(abs(s.commanded_velocity - velocity) < 0.002 for s in statuses[seen:]):
                    latencies.append(time.monotonic() - sent)
                    break
                time.sleep(0.0005)
            time.sleep(0.02)
        rate = (link.decoder.cycles - start_cycles) / (time.monotonic() - start_t)
        errors = link.stats()['bad_checksum']
    finally:
        link.stop()
        server.stop()
    median = statistics.median(latencies) * 1e3 if latencies else float('nan')
    return [
        {'name': 'pty command -> status round trip (median)', 'value': median, 'unit': 'ms',
         'goal': '< 30', 'met': median < 30,
         'note': f'{len(latencies)}/{samples} echoed; status cycle period 10 ms'},
        {'name': 'status cycles received over pty', 'value': rate, 'unit': 'cycles/s',
         'goal': '>= 95', 'met': rate >= 95, 'note': f'{errors} bad checksums'},
    ]


def run():
    """Run every RMP benchmark (about 10 s)."""
    return bench_codec() + bench_reader() + bench_pty_round_trip()


if __name__ == '__main__':
    for row in run():
        print(row)
