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
Where a robot's radio bytes go: a packet count of what leaves one interface, by RTPS writer.

Run inside a host of the hosts harness while a team runs (root; no tcpdump needed):

    sudo ip netns exec rrhost<pid>x<n>-robot1 python3 benchmarks/radio_capture.py eth0 10

It reads every outgoing frame of the interface for the given seconds (an AF_PACKET socket)
and prints bytes/s by destination (address, UDP port) and by RTPS submessage and the writer
it is of or for (DATA, HEARTBEAT, GAP, ACKNACK: built-in writers by name, user writers by
entity id, ending in 02/03), the rest by id, with the first bytes of each kind it has no
name for; RADIO_CAPTURE_PORTS=p1,p2 also counts the submessages to those destination ports
apart. With the RTPS port formula (7400 + 250 domain + offset: even offsets discovery, odd
ones user data) that says which bytes are discovery and which topic writer sends the data.
Plain Python 3, no package imports, so it runs with the system interpreter.
"""

import collections
import os
import socket
import struct
import sys
import time

SUBMESSAGES = {0x06: 'ACKNACK', 0x07: 'HEARTBEAT', 0x08: 'GAP', 0x09: 'INFO_TS',
               0x0c: 'INFO_SRC', 0x0e: 'INFO_DST', 0x12: 'NACK_FRAG', 0x13: 'HEARTBEAT_FRAG',
               0x15: 'DATA', 0x16: 'DATA_FRAG'}
ETH_P_ALL = 0x0003
#: Destination ports whose submessages are also counted apart (RADIO_CAPTURE_PORTS, ',').
PORT_DETAIL = set(os.environ.get('RADIO_CAPTURE_PORTS', '').split(','))
#: The first bytes of the first submessage of each kind this module has no name for.
EXAMPLES: dict = {}
#: Where a submessage names its writer (bytes from the submessage's start): DATA and
#: DATA_FRAG after extra flags, octets to inline QoS and the reader; HEARTBEAT, GAP and
#: ACKNACK after the reader (an ACKNACK's is the writer it acknowledges).
WRITER_AT = {0x15: 12, 0x16: 12, 0x07: 8, 0x08: 8, 0x06: 8, 0x13: 8, 0x12: 8}
#: The RTPS built-in writers (DDSI-RTPS 2.5, 9.3.1.2) and Fast DDS's type lookup ones.
BUILTIN = {'000100c2': 'SPDP participant', '000003c2': 'SEDP publications',
           '000004c2': 'SEDP subscriptions', '000200c2': 'WLP participant message',
           '000300c3': 'type lookup request', '000301c3': 'type lookup reply',
           '00000000': 'unknown (0)'}


def parse_rtps(payload: bytes, counts: collections.Counter, sizes: collections.Counter):
    """Count the submessages of one RTPS message (payload of a UDP datagram)."""
    offset = 20                     # 'RTPS', version, vendor, GUID prefix
    while offset + 4 <= len(payload):
        kind, flags = payload[offset], payload[offset + 1]
        length = struct.unpack('<H' if flags & 1 else '>H', payload[offset + 2:offset + 4])[0]
        if length == 0:             # the last submessage runs to the end of the message
            length = len(payload) - offset - 4
        name = SUBMESSAGES.get(kind, f'0x{kind:02x}')
        at = WRITER_AT.get(kind)
        if at is not None and offset + at + 4 <= len(payload):
            writer = payload[offset + at:offset + at + 4].hex()
            name += ' ' + BUILTIN.get(writer, 'user ' + writer)
        counts[name] += 1
        sizes[name] += length + 4
        if kind not in SUBMESSAGES:
            EXAMPLES.setdefault(name, payload[offset:offset + 4 + min(length, 60)].hex())
        offset += 4 + length


def main() -> int:
    """Capture argv[1] for argv[2] seconds; print the counts."""
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    dev, seconds = sys.argv[1], float(sys.argv[2])
    sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
    sock.bind((dev, 0))
    sock.settimeout(0.5)
    by_dst, dst_bytes = collections.Counter(), collections.Counter()
    by_sub, sub_bytes = collections.Counter(), collections.Counter()
    by_port_sub = collections.defaultdict(collections.Counter)
    port_sub_bytes = collections.defaultdict(collections.Counter)
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            frame, address = sock.recvfrom(65535)
        except socket.timeout:
            continue
        if address[2] != socket.PACKET_OUTGOING:
            continue
        if frame[12:14] != b'\x08\x00' or frame[23] != 17:      # IPv4 UDP only
            by_dst['not UDP'] += 1
            dst_bytes['not UDP'] += len(frame)
            continue
        ihl = (frame[14] & 15) * 4
        port = struct.unpack('!H', frame[14 + ihl + 2:14 + ihl + 4])[0]
        key = f'{socket.inet_ntoa(frame[30:34])}:{port}'
        by_dst[key] += 1
        dst_bytes[key] += len(frame)
        payload = frame[14 + ihl + 8:]
        if payload[:4] == b'RTPS':
            parse_rtps(payload, by_sub, sub_bytes)
            if str(port) in PORT_DETAIL:
                parse_rtps(payload, by_port_sub[port], port_sub_bytes[port])
    print(f'{dev}, {seconds:g} s: frames by destination (count, bytes/s with headers)')
    for key, size in dst_bytes.most_common():
        print(f'  {key:24s} {by_dst[key]:6d} {size / seconds:9.0f}')
    print('RTPS submessages (count, bytes/s of the submessage, mean bytes)')
    for key, size in sub_bytes.most_common():
        print(f'  {key:24s} {by_sub[key]:6d} {size / seconds:9.0f} {size / by_sub[key]:7.1f}')
    for port, counts in by_port_sub.items():
        print(f'RTPS submessages to port {port}')
        for key, size in port_sub_bytes[port].most_common():
            print(f'  {key:24s} {counts[key]:6d} {size / seconds:9.0f}')
    for key, example in EXAMPLES.items():
        print(f'  first {key}: {example}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
