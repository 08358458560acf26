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
One robot's report to its team in radio mode: what its teammates' planners use, in few bytes.

A teammate's planner uses, of ``team/pose`` (geometry_msgs/PoseWithCovarianceStamped, 388
bytes of DATA), the x, y, yaw and the x/y block of the covariance, and of ``team/targets``
(PoseArray, 56 bytes a target) the x and y of each target. A :class:`Report` carries just
those, and :func:`encode` packs it (little endian) as::

    u8 version (1) | u8 flags (bit 0: pose present) | u8 n | n bytes name (UTF-8)
    i32 sec | u32 nanosec                                    the report's stamp
    7 x f32: x, y, yaw, cov_xx, cov_xy, cov_yy, cov_yawyaw    only with the pose flag
    u16 k | k x (f32 x, f32 y)                                 the targets, most important first

48 + 8 k bytes for the name ``/robot1`` with a pose. float32 keeps a position to 8 mm at
100 km from the map origin (the planner merges targets within a metre). :func:`decode`
refuses anything else with a ValueError that says why (a teammate's garbled or foreign bytes
are dropped, never half used).

:func:`frame_bytes` is what one report costs on the radio: the Ethernet frame of the RTPS
message that carries it (DDS's headers and the std_msgs/UInt8MultiArray around the bytes
included), checked against packet captures (docs/deployment.md). No rclpy here.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import re
import struct
from typing import Optional

import numpy as np

VERSION = 1
FLAG_POSE = 0x01
#: Longest robot name (a ROS namespace such as /robot1) a report carries, bytes.
MAX_NAME = 63
#: Most targets one report carries (u16 count; the tracker_adapter's max_targets is lower).
MAX_TARGETS = 2000
_HEAD = struct.Struct('<BBB')
_STAMP = struct.Struct('<iI')
_POSE = struct.Struct('<7f')
_COUNT = struct.Struct('<H')
_NAME = re.compile(r'^(/[A-Za-z_][A-Za-z0-9_]*)+$')
#: float32 limit: positions and variances beyond it cannot be packed.
_F32_MAX = 3.0e38

#: Bytes around a DATA's payload on the radio: Ethernet 14 + IPv4 20 + UDP 8, RTPS header
#: 20, INFO_TS 12, DATA submessage header 24, CDR encapsulation 4, UInt8MultiArray's empty
#: layout (dim count 4 + data_offset 4) and its data length 4.
FRAME_OVERHEAD = 14 + 20 + 8 + 20 + 12 + 24 + 4 + 8 + 4
#: A unicast RTPS message also names its reader's participant (INFO_DST).
INFO_DST = 16


@dataclass
class Report:
    """One robot's pose (or None) and targets, as its teammates' planners use them."""

    name: str
    sec: int
    nanosec: int
    pose: Optional[tuple]           # (x, y, yaw, cov_xx, cov_xy, cov_yy, cov_yawyaw)
    targets: np.ndarray             # (k, 2) x, y in the map frame

    @property
    def stamp(self) -> float:
        """Return the stamp in seconds."""
        return self.sec + self.nanosec * 1e-9


def payload_bytes(name: str, pose: bool, targets: int) -> int:
    """Return the length of an encoded report (before DDS) for a name, pose flag and count."""
    return _HEAD.size + len(name.encode('utf-8')) + _STAMP.size + (_POSE.size if pose else 0) \
        + _COUNT.size + 8 * targets


def frame_bytes(payload: int, unicast: bool = True) -> int:
    """Return the bytes one report of payload bytes takes on the radio, one copy (see above)."""
    padded = payload + (-payload) % 4
    return FRAME_OVERHEAD + (INFO_DST if unicast else 0) + padded


def valid_name(name: str) -> bool:
    """Return True for a name a report may carry: a ROS namespace, at most MAX_NAME bytes."""
    return (isinstance(name, str) and 0 < len(name.encode('utf-8')) <= MAX_NAME
            and _NAME.match(name) is not None)


def encode(report: Report) -> bytes:
    """Return report packed as the module docstring says; ValueError if it cannot be."""
    if not valid_name(report.name):
        raise ValueError(f'robot name must be a ROS namespace of at most {MAX_NAME} bytes, '
                         f'got {report.name!r}')
    name = report.name.encode('utf-8')
    targets = np.asarray(report.targets, dtype=float).reshape(-1, 2)
    if len(targets) > MAX_TARGETS:
        raise ValueError(f'at most {MAX_TARGETS} targets per report, got {len(targets)}')
    values = list(report.pose) if report.pose is not None else []
    if report.pose is not None and len(values) != 7:
        raise ValueError(f'pose must be 7 numbers, got {len(values)}')
    numbers = np.concatenate([np.asarray(values, dtype=float), targets.ravel()])
    if not np.all(np.isfinite(numbers)) or np.any(np.abs(numbers) > _F32_MAX):
        raise ValueError('report values must be finite float32 numbers')
    if not (-2**31 <= int(report.sec) < 2**31 and 0 <= int(report.nanosec) < 10**9):
        raise ValueError(f'stamp out of range: {report.sec}.{report.nanosec}')
    parts = [_HEAD.pack(VERSION, FLAG_POSE if report.pose is not None else 0, len(name)),
             name, _STAMP.pack(int(report.sec), int(report.nanosec))]
    if report.pose is not None:
        parts.append(_POSE.pack(*values))
    parts.append(_COUNT.pack(len(targets)))
    parts.append(targets.astype('<f4').tobytes())
    return b''.join(parts)


def decode(data: bytes) -> Report:
    """Return the Report in data; ValueError (with the reason) for anything not a report."""
    data = bytes(data)
    if len(data) < _HEAD.size:
        raise ValueError(f'{len(data)} bytes: too short for a report')
    version, flags, length = _HEAD.unpack_from(data, 0)
    if version != VERSION:
        raise ValueError(f'report version {version}, expected {VERSION}')
    if flags & ~FLAG_POSE:
        raise ValueError(f'unknown flags 0x{flags:02x}')
    offset = _HEAD.size
    try:
        name = data[offset:offset + length].decode('utf-8')
    except UnicodeDecodeError as error:
        raise ValueError('robot name is not UTF-8') from error
    offset += length
    if len(name.encode('utf-8')) != length or not valid_name(name):
        raise ValueError(f'robot name {name!r} is not a ROS namespace')
    pose_size = _POSE.size if flags & FLAG_POSE else 0
    if len(data) < offset + _STAMP.size + pose_size + _COUNT.size:
        raise ValueError(f'{len(data)} bytes: too short for the report of {name}')
    sec, nanosec = _STAMP.unpack_from(data, offset)
    offset += _STAMP.size
    if nanosec >= 10**9:
        raise ValueError(f'nanosec {nanosec} out of range')
    pose = None
    if pose_size:
        pose = tuple(float(v) for v in _POSE.unpack_from(data, offset))
        offset += pose_size
    (count,) = _COUNT.unpack_from(data, offset)
    offset += _COUNT.size
    if len(data) != offset + 8 * count:
        raise ValueError(f'{len(data)} bytes for {count} targets of {name}: expected '
                         f'{offset + 8 * count}')
    targets = np.frombuffer(data, dtype='<f4', count=2 * count,
                            offset=offset).astype(float).reshape(-1, 2)
    if (pose is not None and not all(math.isfinite(v) for v in pose)) or \
            not np.all(np.isfinite(targets)):
        raise ValueError(f'non-finite values in the report of {name}')
    return Report(name, sec, nanosec, pose, targets)
