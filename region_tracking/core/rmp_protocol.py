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
The Segway RMP "classic" protocol (RMP 50/100/200/400): a pure codec, no I/O.

CAN messages (11-bit id, 8 data bytes) are the unit; the USB/serial link wraps each one in an
18-byte frame with a checksum. This module encodes the host's messages (motion command
0x0413 with its configuration commands, shutdown 0x0412), decodes the RMP's status cycle
(0x0400..0x0407 plus the CU status 0x0680) into one :class:`RmpStatus` per cycle in SI units,
and frames/deframes both directions with a resynchronising :class:`FrameReader`.

Choices where the public sources disagree (see docs/rmp_driver.md):

- velocity and yaw-rate counts are rounded to nearest, halves away from zero (libsegwayrmp
  truncates);
- the configuration parameter is a big-endian 16-bit word in bytes 6-7 (``'word'``, what
  libsegwayrmp sends for values < 256); Player's copy of the byte into 6 and 7 is
  ``'duplicate'``;
- commanded yaw rate in 0x0407 is decoded with 7.8 counts per deg/s by default (the unit of
  the command); libsegwayrmp divides by 1024: pass ``commanded_yaw_divisor``;
- 0x0680: bytes 0-1 are the fault status word, bytes 2-3 the mode word (0x0080 motors
  enabled, 0x0100 balance mode).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
import struct
from typing import Iterable, NamedTuple, Optional

# --- message ids -------------------------------------------------------------------------
CMD_ID = 0x0413
SHUTDOWN_ID = 0x0412
STATUS_IDS = tuple(range(0x0400, 0x0408))
STATUS_FIRST = 0x0400
STATUS_LAST = 0x0407
CU_STATUS_ID = 0x0680

# --- configuration command ids (slot 2 of 0x0413) ----------------------------------------
CFG_NONE = 0
CFG_MAX_VELOCITY_SCALE = 10
CFG_MAX_ACCELERATION_SCALE = 11
CFG_MAX_TURN_RATE_SCALE = 12
CFG_GAIN_SCHEDULE = 13
CFG_CURRENT_LIMIT_SCALE = 14
CFG_BALANCE_LOCKOUT = 15
CFG_OPERATIONAL_MODE = 16
CFG_RESET_INTEGRATORS = 50

GAIN_SCHEDULES = {'light': 0, 'tall': 1, 'heavy': 2}
OPERATIONAL_MODES = {'disabled': 0, 'tractor': 1, 'balance': 2, 'power_down': 3}
MODE_NAMES = {v: k for k, v in OPERATIONAL_MODES.items()}
GAIN_NAMES = {v: k for k, v in GAIN_SCHEDULES.items()}

RESET_RIGHT_WHEEL = 0x01
RESET_LEFT_WHEEL = 0x02
RESET_YAW = 0x04
RESET_FORE_AFT = 0x08
RESET_ALL = 0x0F

# --- protocol ranges -----------------------------------------------------------------------
VELOCITY_COUNTS_LIMIT = 1176
YAW_RATE_COUNTS_LIMIT = 1024
COUNTS_PER_DEG = 7.8

# CU status bits (mode word, bytes 2-3 of 0x0680)
CU_MOTORS_ENABLED = 0x0080
CU_BALANCE_MODE = 0x0100

# --- USB/serial framing --------------------------------------------------------------------
FRAME_LEN = 18
HEADER = b'\xf0\x55'
HOST_CHANNEL = 0x00
CHANNEL_A = 0xAA
CHANNEL_B = 0xBB

_INT16 = struct.Struct('>h')
_UINT16 = struct.Struct('>H')
_WORDS = struct.Struct('>hhhh')
_UWORDS = struct.Struct('>HHHH')


class ProtocolError(ValueError):
    """A message or frame that cannot be encoded or decoded."""


@dataclass(frozen=True)
class RmpType:
    """Scale factors of one RMP model."""

    name: str
    counts_per_mps: float
    counts_per_m: float
    counts_per_rev: float
    counts_per_nm: float

    @property
    def max_velocity(self) -> float:
        """Largest velocity the command can carry, m/s."""
        return VELOCITY_COUNTS_LIMIT / self.counts_per_mps

    @property
    def counts_per_rad(self) -> float:
        """Integrated-yaw counts per radian."""
        return self.counts_per_rev / (2.0 * math.pi)


RMP_TYPES = {
    'rmp50': RmpType('rmp50', 401.0, 40181.0, 117031.0, 1463.0),
    'rmp100': RmpType('rmp100', 401.0, 40181.0, 117031.0, 1463.0),
    'rmp200': RmpType('rmp200', 332.0, 33215.0, 112644.0, 1094.0),
    'rmp400': RmpType('rmp400', 332.0, 33215.0, 112644.0, 1094.0),
}
DEFAULT_RMP_TYPE = 'rmp200'
#: Largest yaw rate the command can carry, rad/s (same on all models).
MAX_YAW_RATE = math.radians(YAW_RATE_COUNTS_LIMIT / COUNTS_PER_DEG)


def rmp_type(name: str) -> RmpType:
    """Return the scale factors of the model called name (rmp50, rmp100, rmp200, rmp400)."""
    try:
        return RMP_TYPES[name]
    except KeyError:
        raise ProtocolError(f'unknown rmp_type {name!r}, expected one of {sorted(RMP_TYPES)}')


class CanMessage(NamedTuple):
    """One CAN message: 11-bit id and exactly 8 data bytes."""

    can_id: int
    data: bytes


# --- small integer helpers -----------------------------------------------------------------
def _clamp_int(value: float, limit: int) -> int:
    return int(max(-limit, min(limit, value)))


def _round_half_away(value: float) -> int:
    return int(math.copysign(math.floor(abs(value) + 0.5), value))


def _round_counts(value: float, limit: int) -> int:
    if not math.isfinite(value):
        raise ProtocolError(f'cannot encode a non-finite value {value!r}')
    return _clamp_int(_round_half_away(max(-1e9, min(1e9, value))), limit)


def to_int16(value: int) -> int:
    """Reinterpret the low 16 bits of value as a signed integer."""
    value &= 0xFFFF
    return value - 0x10000 if value & 0x8000 else value


def to_int32(value: int) -> int:
    """Reinterpret the low 32 bits of value as a signed integer."""
    value &= 0xFFFFFFFF
    return value - 0x100000000 if value & 0x80000000 else value


def pack_int32_swapped(value: int) -> bytes:
    """Encode an int32 as the RMP does: low 16 bits first, then high 16 bits (each BE)."""
    value &= 0xFFFFFFFF
    return _UINT16.pack(value & 0xFFFF) + _UINT16.pack(value >> 16)


def unpack_int32_swapped(data: bytes) -> int:
    """Decode a word-swapped int32 (4 bytes: low word BE, high word BE)."""
    low, high = struct.unpack('>HH', data[:4])
    return to_int32((high << 16) | low)


# --- host -> RMP ---------------------------------------------------------------------------
def velocity_counts(velocity: float, rmp: RmpType) -> int:
    """Velocity command counts for velocity m/s, rounded and limited to +/-1176."""
    return _round_counts(velocity * rmp.counts_per_mps, VELOCITY_COUNTS_LIMIT)


def yaw_rate_counts(yaw_rate: float) -> int:
    """Yaw-rate command counts for yaw_rate rad/s (CCW positive), limited to +/-1024."""
    return _round_counts(math.degrees(yaw_rate) * COUNTS_PER_DEG, YAW_RATE_COUNTS_LIMIT)


def _pack_config_param(param: int, layout: str) -> bytes:
    if not 0 <= param <= 0xFFFF:
        raise ProtocolError(f'configuration parameter {param} out of range')
    if layout == 'word':
        return _UINT16.pack(param)
    if layout == 'duplicate':
        return bytes((param & 0xFF, param & 0xFF))
    raise ProtocolError(f"unknown config layout {layout!r}, expected 'word' or 'duplicate'")


def command_message(velocity: float, yaw_rate: float, rmp: RmpType,
                    config_id: int = CFG_NONE, config_param: int = 0,
                    layout: str = 'word') -> CanMessage:
    """
    Build motion command 0x0413: velocity m/s and yaw rate rad/s, plus a config command.

    Non-finite velocity or yaw rate raises :class:`ProtocolError` (never encoded).
    """
    data = (_INT16.pack(velocity_counts(velocity, rmp)) + _INT16.pack(yaw_rate_counts(yaw_rate))
            + _UINT16.pack(config_id & 0xFFFF) + _pack_config_param(config_param, layout))
    return CanMessage(CMD_ID, data)


def shutdown_message() -> CanMessage:
    """Build shutdown message 0x0412 (the RMP powers down)."""
    return CanMessage(SHUTDOWN_ID, bytes(8))


def _scale(value: float, steps: int) -> int:
    if not math.isfinite(value):
        raise ProtocolError(f'scale must be finite, got {value!r}')
    return int(math.floor(max(0.0, min(1.0, value)) * steps))


def config_max_velocity_scale(scale: float) -> tuple[int, int]:
    """Return the config (id, param) for the max velocity scale in [0, 1] (16 steps)."""
    return CFG_MAX_VELOCITY_SCALE, _scale(scale, 16)


def config_max_acceleration_scale(scale: float) -> tuple[int, int]:
    """Return the config (id, param) for the max acceleration scale in [0, 1] (16 steps)."""
    return CFG_MAX_ACCELERATION_SCALE, _scale(scale, 16)


def config_max_turn_rate_scale(scale: float) -> tuple[int, int]:
    """Return the config (id, param) for the max turn-rate scale in [0, 1] (16 steps)."""
    return CFG_MAX_TURN_RATE_SCALE, _scale(scale, 16)


def config_gain_schedule(schedule: str) -> tuple[int, int]:
    """Return the config (id, param) for the gain schedule: light, tall or heavy."""
    if schedule not in GAIN_SCHEDULES:
        raise ProtocolError(f'unknown gain schedule {schedule!r}')
    return CFG_GAIN_SCHEDULE, GAIN_SCHEDULES[schedule]


def config_current_limit_scale(scale: float) -> tuple[int, int]:
    """Return the config (id, param) for the current limit scale in [0, 1] (256 steps)."""
    return CFG_CURRENT_LIMIT_SCALE, _scale(scale, 256)


def config_balance_lockout(locked: bool) -> tuple[int, int]:
    """Return the config (id, param) locking (True) or allowing (False) balance mode."""
    return CFG_BALANCE_LOCKOUT, 1 if locked else 0


def config_operational_mode(mode: str) -> tuple[int, int]:
    """Return the config (id, param) for the operational mode: disabled, tractor, balance."""
    if mode not in OPERATIONAL_MODES:
        raise ProtocolError(f'unknown operational mode {mode!r}')
    return CFG_OPERATIONAL_MODE, OPERATIONAL_MODES[mode]


def config_reset_integrators(mask: int = RESET_ALL) -> tuple[int, int]:
    """Return the config (id, param) resetting the integrators in mask (0x01..0x0F)."""
    if not 0 < mask <= RESET_ALL:
        raise ProtocolError(f'reset mask {mask:#x} out of range')
    return CFG_RESET_INTEGRATORS, mask


@dataclass(frozen=True)
class Command:
    """A decoded 0x0413 command, in counts and in SI units."""

    velocity_counts: int
    yaw_rate_counts: int
    config_id: int
    config_param: int
    velocity: float
    yaw_rate: float


def decode_command(msg: CanMessage, rmp: RmpType, layout: str = 'word') -> Command:
    """Decode a 0x0413 command message (what the RMP, or its emulator, reads)."""
    if msg.can_id != CMD_ID or len(msg.data) != 8:
        raise ProtocolError(f'not a command message: id {msg.can_id:#06x}')
    vel, yaw, cfg = struct.unpack('>hhH', msg.data[:6])
    param = _UINT16.unpack(msg.data[6:8])[0] if layout == 'word' else msg.data[7]
    return Command(vel, yaw, cfg, param, vel / rmp.counts_per_mps,
                   math.radians(yaw / COUNTS_PER_DEG))


# --- RMP -> host: status -------------------------------------------------------------------
@dataclass
class RmpStatus:
    """One status cycle of the RMP in SI units (m, m/s, rad, rad/s, V, N m, s)."""

    pitch: float = 0.0
    pitch_rate: float = 0.0
    roll: float = 0.0
    roll_rate: float = 0.0
    left_wheel_speed: float = 0.0
    right_wheel_speed: float = 0.0
    yaw_rate: float = 0.0
    servo_frames: float = 0.0
    left_wheel_counts: int = 0
    right_wheel_counts: int = 0
    fore_aft_counts: int = 0
    yaw_counts: int = 0
    left_wheel_distance: float = 0.0
    right_wheel_distance: float = 0.0
    fore_aft_distance: float = 0.0
    integrated_yaw: float = 0.0
    left_torque: float = 0.0
    right_torque: float = 0.0
    operational_mode: int = 0
    gain_schedule: int = 0
    ui_battery_voltage: float = 0.0
    powerbase_battery_voltage: float = 0.0
    commanded_velocity: float = 0.0
    commanded_yaw_rate: float = 0.0
    fault_status: int = 0
    mode_status: int = 0
    has_cu_status: bool = False
    build_id: int = 0

    @property
    def motors_enabled(self) -> bool:
        """Return True when the CU reports the motors enabled (0x0680)."""
        return bool(self.mode_status & CU_MOTORS_ENABLED)

    @property
    def balance_mode(self) -> bool:
        """Return True when the CU reports balance mode (0x0680)."""
        return bool(self.mode_status & CU_BALANCE_MODE)

    @property
    def mode_name(self) -> str:
        """Return the operational mode as a word (disabled, tractor, balance, power_down)."""
        return MODE_NAMES.get(self.operational_mode, f'unknown({self.operational_mode})')

    @property
    def gain_name(self) -> str:
        """Return the gain schedule as a word (light, tall, heavy)."""
        return GAIN_NAMES.get(self.gain_schedule, f'unknown({self.gain_schedule})')


def _deg(counts: int) -> float:
    return math.radians(counts / COUNTS_PER_DEG)


class StatusDecoder:
    """
    Assemble the status messages of one cycle into one :class:`RmpStatus`.

    Feed every received message to :meth:`feed`; it returns the record when 0x0407 ends a
    cycle in which 0x0401..0x0406 all arrived, else None. 0x0680 (CU status) is kept and
    attached to the following records. Incomplete cycles are counted and dropped.
    """

    def __init__(self, rmp: RmpType, commanded_yaw_divisor: float = COUNTS_PER_DEG):
        """Decode with the scale factors of rmp; see the module note on the yaw divisor."""
        if not (math.isfinite(commanded_yaw_divisor) and commanded_yaw_divisor > 0):
            raise ProtocolError('commanded_yaw_divisor must be a positive number')
        self.rmp = rmp
        self.commanded_yaw_divisor = commanded_yaw_divisor
        self.cycles = 0
        self.incomplete_cycles = 0
        self.ignored_messages = 0
        self._seen: set[int] = set()
        self._status = RmpStatus()
        self._fault_status = 0
        self._mode_status = 0
        self._has_cu = False

    def feed(self, msg: CanMessage) -> Optional[RmpStatus]:
        """Take one message; return a completed status record or None."""
        can_id, data = msg
        if len(data) != 8:
            self.ignored_messages += 1
            return None
        if can_id == CU_STATUS_ID:
            self._fault_status, self._mode_status = struct.unpack('>HH', data[:4])
            self._has_cu = True
            return None
        if can_id not in STATUS_IDS:
            self.ignored_messages += 1
            return None
        if can_id == STATUS_FIRST:
            if self._seen - {STATUS_FIRST}:
                self.incomplete_cycles += 1
            self._seen = set()
            self._status = RmpStatus()
        self._decode_into(self._status, can_id, data)
        self._seen.add(can_id)
        if can_id != STATUS_LAST:
            return None
        complete = all(i in self._seen for i in range(0x0401, 0x0408))
        status = self._status
        self._seen = set()
        self._status = RmpStatus()
        if not complete:
            self.incomplete_cycles += 1
            return None
        status.fault_status = self._fault_status
        status.mode_status = self._mode_status
        status.has_cu_status = self._has_cu
        self.cycles += 1
        return status

    def _decode_into(self, s: RmpStatus, can_id: int, data: bytes) -> None:
        rmp = self.rmp
        if can_id == 0x0400:
            s.build_id = _UINT16.unpack(data[:2])[0]
        elif can_id == 0x0401:
            pitch, pitch_rate, roll, roll_rate = _WORDS.unpack(data)
            s.pitch, s.pitch_rate = _deg(pitch), _deg(pitch_rate)
            s.roll, s.roll_rate = _deg(roll), _deg(roll_rate)
        elif can_id == 0x0402:
            left, right, yaw_rate = struct.unpack('>hhh', data[:6])
            s.left_wheel_speed = left / rmp.counts_per_mps
            s.right_wheel_speed = right / rmp.counts_per_mps
            s.yaw_rate = _deg(yaw_rate)
            s.servo_frames = _UINT16.unpack(data[6:8])[0] * 0.01
        elif can_id == 0x0403:
            s.left_wheel_counts = unpack_int32_swapped(data[0:4])
            s.right_wheel_counts = unpack_int32_swapped(data[4:8])
            s.left_wheel_distance = s.left_wheel_counts / rmp.counts_per_m
            s.right_wheel_distance = s.right_wheel_counts / rmp.counts_per_m
        elif can_id == 0x0404:
            s.fore_aft_counts = unpack_int32_swapped(data[0:4])
            s.yaw_counts = unpack_int32_swapped(data[4:8])
            s.fore_aft_distance = s.fore_aft_counts / rmp.counts_per_m
            s.integrated_yaw = s.yaw_counts / rmp.counts_per_rad
        elif can_id == 0x0405:
            left, right = struct.unpack('>hh', data[:4])
            s.left_torque = left / rmp.counts_per_nm
            s.right_torque = right / rmp.counts_per_nm
        elif can_id == 0x0406:
            mode, gain, ui_raw, base_raw = _UWORDS.unpack(data)
            s.operational_mode, s.gain_schedule = mode, gain
            s.ui_battery_voltage = ui_raw * 0.0125 + 1.4
            s.powerbase_battery_voltage = base_raw / 4.0
        elif can_id == 0x0407:
            vel, yaw = struct.unpack('>hh', data[:4])
            s.commanded_velocity = vel / rmp.counts_per_mps
            s.commanded_yaw_rate = math.radians(yaw / self.commanded_yaw_divisor)


def _i16(value: float) -> int:
    return _clamp_int(_round_half_away(max(-1e9, min(1e9, value))), 0x7FFF)


def _u16(value: float) -> int:
    return int(max(0, min(0xFFFF, _round_half_away(max(-1e9, min(1e9, value))))))


def encode_status_cycle(s: RmpStatus, rmp: RmpType, include_cu: bool = True,
                        commanded_yaw_divisor: float = COUNTS_PER_DEG) -> list[CanMessage]:
    """
    Encode a status record as the RMP sends it: 0x0400..0x0407, then 0x0680 if include_cu.

    The int32 integrators are taken from the *_counts fields (wrapped to 32 bits); the
    other fields are quantised to the protocol's resolution.
    """
    def deg_counts(angle: float) -> int:
        return _i16(math.degrees(angle) * COUNTS_PER_DEG)

    msgs = [
        CanMessage(0x0400, _UINT16.pack(s.build_id & 0xFFFF) + bytes(6)),
        CanMessage(0x0401, _WORDS.pack(deg_counts(s.pitch), deg_counts(s.pitch_rate),
                                       deg_counts(s.roll), deg_counts(s.roll_rate))),
        CanMessage(0x0402, struct.pack('>hhhH', _i16(s.left_wheel_speed * rmp.counts_per_mps),
                                       _i16(s.right_wheel_speed * rmp.counts_per_mps),
                                       deg_counts(s.yaw_rate), _u16(s.servo_frames / 0.01))),
        CanMessage(0x0403, pack_int32_swapped(s.left_wheel_counts)
                   + pack_int32_swapped(s.right_wheel_counts)),
        CanMessage(0x0404, pack_int32_swapped(s.fore_aft_counts)
                   + pack_int32_swapped(s.yaw_counts)),
        CanMessage(0x0405, struct.pack('>hh', _i16(s.left_torque * rmp.counts_per_nm),
                                       _i16(s.right_torque * rmp.counts_per_nm)) + bytes(4)),
        CanMessage(0x0406, _UWORDS.pack(_u16(s.operational_mode), _u16(s.gain_schedule),
                                        _u16((s.ui_battery_voltage - 1.4) / 0.0125),
                                        _u16(s.powerbase_battery_voltage * 4.0))),
        CanMessage(0x0407, struct.pack(
            '>hh', _i16(s.commanded_velocity * rmp.counts_per_mps),
            _i16(math.degrees(s.commanded_yaw_rate) * commanded_yaw_divisor)) + bytes(4)),
    ]
    if include_cu:
        msgs.append(CanMessage(CU_STATUS_ID, struct.pack('>HH', s.fault_status & 0xFFFF,
                                                         s.mode_status & 0xFFFF) + bytes(4)))
    return msgs


# --- 18-byte USB/serial frames -------------------------------------------------------------
def checksum(frame17: bytes | bytearray) -> int:
    """Checksum of the first 17 bytes of a frame (16-bit sum folded twice, negated)."""
    s = sum(frame17[:17]) & 0xFFFF
    s = (s & 0xFF) + (s >> 8)
    s = (s & 0xFF) + (s >> 8)
    return (~s + 1) & 0xFF


def _check_message(msg: CanMessage) -> None:
    if not 0 <= msg.can_id <= 0x7FF or len(msg.data) != 8:
        raise ProtocolError(f'bad CAN message id={msg.can_id!r} len={len(msg.data)}')


def encode_host_frame(msg: CanMessage) -> bytes:
    """Frame a host -> RMP message: id big-endian in bytes 6-7, data in 9-16, checksum."""
    _check_message(msg)
    body = bytearray(17)
    body[0:2] = HEADER
    body[2] = HOST_CHANNEL
    body[6] = (msg.can_id >> 8) & 0xFF
    body[7] = msg.can_id & 0xFF
    body[9:17] = msg.data
    return bytes(body) + bytes((checksum(body),))


def encode_rmp_frame(msg: CanMessage, channel: int = CHANNEL_A) -> bytes:
    """Frame an RMP -> host message: CAN-register id in bytes 4-5, data in 9-16, checksum."""
    _check_message(msg)
    body = bytearray(17)
    body[0:2] = HEADER
    body[2] = channel
    body[4] = (msg.can_id >> 3) & 0xFF
    body[5] = (msg.can_id & 0x07) << 5
    body[9:17] = msg.data
    return bytes(body) + bytes((checksum(body),))


def decode_frame(frame: bytes, direction: str = 'from_rmp') -> tuple[int, CanMessage]:
    """
    Decode one 18-byte frame into (channel, message); raise ProtocolError if invalid.

    direction is 'from_rmp' (what the host reads) or 'from_host' (what the RMP reads).
    """
    if len(frame) != FRAME_LEN or frame[0:2] != HEADER:
        raise ProtocolError('not an 18-byte frame with the 0xF0 0x55 header')
    if checksum(frame) != frame[17]:
        raise ProtocolError('bad checksum')
    channel = frame[2]
    if direction == 'from_rmp':
        if channel not in (CHANNEL_A, CHANNEL_B):
            raise ProtocolError(f'bad channel {channel:#04x}')
        can_id = ((frame[4] << 3) | ((frame[5] >> 5) & 7)) & 0xFFF
    elif direction == 'from_host':
        can_id = (frame[6] << 8) | frame[7]
    else:
        raise ProtocolError(f'unknown direction {direction!r}')
    return channel, CanMessage(can_id, bytes(frame[9:17]))


@dataclass
class FrameStats:
    """Counters of a :class:`FrameReader`."""

    frames: int = 0
    bad_checksum: int = 0
    bad_channel: int = 0
    garbage_bytes: int = 0
    channel_b: int = 0
    bytes_in: int = 0

    def as_dict(self) -> dict:
        """Return the counters as a plain dict."""
        return dict(self.__dict__)


@dataclass
class FrameReader:
    """
    Turn a byte stream into messages, resynchronising on 0xF0 0x55 after garbage.

    Bad checksums and bytes that belong to no valid frame are counted in :attr:`stats`, never
    raised. Frames from channel B (the RMP's second processor) are counted and skipped unless
    keep_channel_b.
    """

    direction: str = 'from_rmp'
    keep_channel_b: bool = False
    stats: FrameStats = field(default_factory=FrameStats)
    _buf: bytearray = field(default_factory=bytearray)

    def __post_init__(self) -> None:
        """Check the direction."""
        if self.direction not in ('from_rmp', 'from_host'):
            raise ProtocolError(f'unknown direction {self.direction!r}')

    def feed(self, data: bytes) -> list[CanMessage]:
        """Append bytes; return every complete valid message now available, in order."""
        buf = self._buf
        buf += data
        self.stats.bytes_in += len(data)
        out: list[CanMessage] = []
        pos = 0
        n = len(buf)
        while True:
            start = buf.find(HEADER, pos)
            if start < 0:
                # Keep a trailing 0xF0 that may start the next header.
                keep = 1 if n > pos and buf[n - 1] == 0xF0 else 0
                self.stats.garbage_bytes += (n - keep) - pos
                pos = n - keep
                break
            self.stats.garbage_bytes += start - pos
            pos = start
            if n - pos < FRAME_LEN:
                break
            frame = bytes(buf[pos:pos + FRAME_LEN])
            if checksum(frame) != frame[17]:
                self.stats.bad_checksum += 1
                self.stats.garbage_bytes += 1
                pos += 1
                continue
            channel = frame[2]
            if self.direction == 'from_rmp' and channel not in (CHANNEL_A, CHANNEL_B):
                self.stats.bad_channel += 1
                self.stats.garbage_bytes += 1
                pos += 1
                continue
            _, msg = decode_frame(frame, self.direction)
            pos += FRAME_LEN
            if channel == CHANNEL_B and not self.keep_channel_b:
                self.stats.channel_b += 1
                continue
            self.stats.frames += 1
            out.append(msg)
        del buf[:pos]
        return out

    def pending(self) -> int:
        """Return the number of buffered bytes not yet part of a frame."""
        return len(self._buf)


def frames_from_rmp(msgs: Iterable[CanMessage], channel: int = CHANNEL_A) -> bytes:
    """Concatenate the RMP -> host frames of msgs (for emulators and tests)."""
    return b''.join(encode_rmp_frame(m, channel) for m in msgs)
