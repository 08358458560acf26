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

"""Byte-exact, round-trip and fuzz tests of the Segway RMP codec (core/rmp_protocol.py)."""

import math
import struct

from hypothesis import given, settings, strategies as st
import pytest
from region_tracking.core import rmp_protocol as rp

RMP200 = rp.rmp_type('rmp200')
RMP100 = rp.rmp_type('rmp100')


# --- scale factors and counts ----------------------------------------------------------------
def test_scale_tables():
    assert RMP200.counts_per_mps == 332 and RMP200.counts_per_m == 33215
    assert RMP200.counts_per_rev == 112644 and RMP200.counts_per_nm == 1094
    assert RMP100.counts_per_mps == 401 and RMP100.counts_per_m == 40181
    assert RMP100.counts_per_rev == 117031 and RMP100.counts_per_nm == 1463
    assert rp.rmp_type('rmp50') == rp.RMP_TYPES['rmp50']
    assert rp.rmp_type('rmp400').counts_per_mps == 332
    assert rp.DEFAULT_RMP_TYPE == 'rmp200'
    with pytest.raises(rp.ProtocolError):
        rp.rmp_type('rmp999')


def test_velocity_counts_from_the_facts():
    assert rp.velocity_counts(0.5, RMP200) == 166      # 0.5 m/s on an RMP 200
    assert rp.velocity_counts(-0.5, RMP200) == -166
    assert rp.velocity_counts(0.5, RMP100) == 201      # 200.5 rounds away from zero
    assert rp.velocity_counts(100.0, RMP200) == 1176   # limited to the protocol's range
    assert rp.velocity_counts(-100.0, RMP200) == -1176


def test_yaw_rate_counts():
    assert rp.yaw_rate_counts(math.radians(10.0)) == 78   # 7.8 counts per deg/s
    assert rp.yaw_rate_counts(0.1) == 45                  # 5.7296 deg/s * 7.8 = 44.69
    assert rp.yaw_rate_counts(-0.1) == -45
    assert rp.yaw_rate_counts(10.0) == 1024
    assert rp.yaw_rate_counts(-10.0) == -1024


def test_non_finite_is_never_encoded():
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(rp.ProtocolError):
            rp.command_message(bad, 0.0, RMP200)
        with pytest.raises(rp.ProtocolError):
            rp.command_message(0.0, bad, RMP200)
        with pytest.raises(rp.ProtocolError):
            rp.config_max_velocity_scale(bad)


# --- command message and frames --------------------------------------------------------------
def test_command_message_bytes():
    msg = rp.command_message(0.5, 0.1, RMP200)
    assert msg.can_id == 0x0413
    assert msg.data == bytes([0x00, 0xA6, 0x00, 0x2D, 0, 0, 0, 0])
    msg = rp.command_message(-0.5, -0.1, RMP200)
    assert msg.data == bytes([0xFF, 0x5A, 0xFF, 0xD3, 0, 0, 0, 0])


def test_known_host_frame_and_checksum():
    frame = rp.encode_host_frame(rp.command_message(0.5, 0.0, RMP200))
    # Sum of bytes 0..16 = 0x0202 -> folded 0x04 -> checksum (~4 + 1) & 0xFF = 0xFC.
    assert frame == bytes([0xF0, 0x55, 0x00, 0x00, 0x00, 0x00, 0x04, 0x13, 0x00,
                           0x00, 0xA6, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xFC])
    assert rp.checksum(frame) == 0xFC
    assert len(frame) == rp.FRAME_LEN


def test_checksum_folds_carries():
    # 17 bytes of 0xFF: sum 0x10EF -> 0xEF + 0x10 = 0xFF -> 0xFF + 0 -> (~0xFF + 1) & 0xFF = 1
    assert rp.checksum(bytes([0xFF] * 17)) == 0x01
    # sum 0x1FF -> 0xFF + 0x01 = 0x100 -> 0x00 + 0x01 = 0x01 -> 0xFF
    assert rp.checksum(bytes([0xFF, 0xFF, 0x01] + [0] * 14)) == 0xFF
    assert rp.checksum(bytes(17)) == 0x00


def test_rmp_frame_id_layout():
    frame = rp.encode_rmp_frame(rp.CanMessage(0x0401, bytes(range(8))))
    assert frame[:3] == bytes([0xF0, 0x55, 0xAA])
    assert frame[4] == 0x80 and frame[5] == 0x20      # (0x401 >> 3), (0x401 & 7) << 5
    assert frame[9:17] == bytes(range(8))
    channel, msg = rp.decode_frame(frame)
    assert channel == 0xAA and msg == rp.CanMessage(0x0401, bytes(range(8)))
    bad = bytearray(frame)
    bad[10] ^= 1
    with pytest.raises(rp.ProtocolError):
        rp.decode_frame(bytes(bad))


def test_shutdown_message():
    assert rp.shutdown_message() == rp.CanMessage(0x0412, bytes(8))
    frame = rp.encode_host_frame(rp.shutdown_message())
    assert frame[6:8] == b'\x04\x12'


def test_configuration_commands():
    assert rp.config_max_velocity_scale(0.5) == (10, 8)
    assert rp.config_max_velocity_scale(1.0) == (10, 16)
    assert rp.config_max_velocity_scale(2.0) == (10, 16)     # clamped to [0, 1]
    assert rp.config_max_acceleration_scale(0.3) == (11, 4)  # floor(4.8)
    assert rp.config_max_turn_rate_scale(0.0) == (12, 0)
    assert rp.config_gain_schedule('light') == (13, 0)
    assert rp.config_gain_schedule('tall') == (13, 1)
    assert rp.config_gain_schedule('heavy') == (13, 2)
    assert rp.config_current_limit_scale(1.0) == (14, 256)
    assert rp.config_current_limit_scale(0.5) == (14, 128)
    assert rp.config_balance_lockout(True) == (15, 1)
    assert rp.config_balance_lockout(False) == (15, 0)
    assert rp.config_operational_mode('tractor') == (16, 1)
    assert rp.config_operational_mode('balance') == (16, 2)
    assert rp.config_operational_mode('disabled') == (16, 0)
    assert rp.config_reset_integrators() == (50, 0x0F)
    assert rp.config_reset_integrators(rp.RESET_YAW) == (50, 0x04)
    with pytest.raises(rp.ProtocolError):
        rp.config_gain_schedule('medium')
    with pytest.raises(rp.ProtocolError):
        rp.config_reset_integrators(0x10)


def test_config_rides_in_slots_2_and_3():
    msg = rp.command_message(0.0, 0.0, RMP200, *rp.config_current_limit_scale(1.0))
    assert msg.data == bytes([0, 0, 0, 0, 0x00, 0x0E, 0x01, 0x00])
    msg = rp.command_message(0.0, 0.0, RMP200, *rp.config_max_velocity_scale(0.5),
                             layout='duplicate')
    assert msg.data == bytes([0, 0, 0, 0, 0x00, 0x0A, 0x08, 0x08])
    cmd = rp.decode_command(rp.command_message(0.5, 0.1, RMP200, 50, 0x0F), RMP200)
    assert (cmd.velocity_counts, cmd.yaw_rate_counts, cmd.config_id, cmd.config_param) == \
        (166, 45, 50, 0x0F)


# --- status decoding ---------------------------------------------------------------------------
def _cycle(**fields):
    data = {
        0x0400: bytes(8),
        0x0401: struct.pack('>hhhh', 78, -39, 156, 0),
        0x0402: struct.pack('>hhhH', 166, -166, 78, 250),
        0x0403: bytes([0x56, 0x78, 0x12, 0x34, 0xFF, 0xFF, 0xFF, 0xFF]),
        0x0404: rp.pack_int32_swapped(33215) + rp.pack_int32_swapped(112644),
        0x0405: struct.pack('>hh', 1094, -547) + bytes(4),
        0x0406: struct.pack('>HHHH', 2, 1, 848, 288),
        0x0407: struct.pack('>hh', 166, 78) + bytes(4),
    }
    data.update(fields)
    return [rp.CanMessage(i, data[i]) for i in sorted(data)]


def test_status_cycle_decodes_to_si_units():
    decoder = rp.StatusDecoder(RMP200)
    decoder.feed(rp.CanMessage(0x0680, bytes([0x00, 0x00, 0x01, 0x80, 0, 0, 0, 0])))
    out = [decoder.feed(m) for m in _cycle()]
    assert out[:-1] == [None] * 7
    s = out[-1]
    assert s.pitch == pytest.approx(math.radians(10.0))
    assert s.pitch_rate == pytest.approx(math.radians(-5.0))
    assert s.roll == pytest.approx(math.radians(20.0))
    assert s.left_wheel_speed == pytest.approx(0.5, abs=1e-3)
    assert s.right_wheel_speed == pytest.approx(-0.5, abs=1e-3)
    assert s.yaw_rate == pytest.approx(math.radians(10.0))
    assert s.servo_frames == pytest.approx(2.5)
    assert s.left_wheel_counts == 0x12345678          # word-swapped int32
    assert s.right_wheel_counts == -1
    assert s.left_wheel_distance == pytest.approx(0x12345678 / 33215)
    assert s.fore_aft_distance == pytest.approx(1.0)
    assert s.integrated_yaw == pytest.approx(2 * math.pi)
    assert s.left_torque == pytest.approx(1.0) and s.right_torque == pytest.approx(-0.5)
    assert s.operational_mode == 2 and s.mode_name == 'balance'
    assert s.gain_schedule == 1 and s.gain_name == 'tall'
    assert s.ui_battery_voltage == pytest.approx(12.0)
    assert s.powerbase_battery_voltage == pytest.approx(72.0)
    assert s.commanded_velocity == pytest.approx(0.5, abs=1e-3)
    assert s.commanded_yaw_rate == pytest.approx(math.radians(10.0))
    assert s.motors_enabled and s.balance_mode and s.has_cu_status
    assert decoder.cycles == 1


def test_commanded_yaw_divisor_is_selectable():
    decoder = rp.StatusDecoder(RMP200, commanded_yaw_divisor=1024.0)
    s = [decoder.feed(m) for m in _cycle()][-1]
    assert s.commanded_yaw_rate == pytest.approx(math.radians(78 / 1024.0))


def test_incomplete_cycle_is_dropped_and_counted():
    decoder = rp.StatusDecoder(RMP200)
    msgs = [m for m in _cycle() if m.can_id != 0x0403]
    assert all(decoder.feed(m) is None for m in msgs)
    assert decoder.incomplete_cycles == 1 and decoder.cycles == 0
    assert [decoder.feed(m) for m in _cycle()][-1] is not None
    assert decoder.feed(rp.CanMessage(0x0401, b'\x00')) is None   # wrong length
    assert decoder.feed(rp.CanMessage(0x0123, bytes(8))) is None  # not a status id
    assert decoder.ignored_messages == 2


@settings(deadline=None)
@given(st.integers(-2**31, 2**31 - 1))
def test_int32_word_swap_roundtrip(value):
    data = rp.pack_int32_swapped(value)
    assert rp.unpack_int32_swapped(data) == value
    assert data[0:2] == struct.pack('>H', value & 0xFFFF)      # low word first


# --- round-trip properties -----------------------------------------------------------------
@settings(deadline=None)
@given(st.floats(-3.5, 3.5), st.floats(-2.25, 2.25), st.sampled_from(sorted(rp.RMP_TYPES)))
def test_command_roundtrip(velocity, yaw_rate, name):
    rmp = rp.rmp_type(name)
    cmd = rp.decode_command(rp.command_message(velocity, yaw_rate, rmp), rmp)
    expected = max(-rmp.max_velocity, min(rmp.max_velocity, velocity))   # limited to 1176
    assert abs(cmd.velocity - expected) <= 0.5 / rmp.counts_per_mps + 1e-12
    assert abs(cmd.yaw_rate - yaw_rate) <= math.radians(0.5 / 7.8) + 1e-12


@settings(deadline=None)
@given(st.integers(0, 0x7FF), st.binary(min_size=8, max_size=8))
def test_frame_roundtrip_both_directions(can_id, data):
    msg = rp.CanMessage(can_id, data)
    assert rp.decode_frame(rp.encode_host_frame(msg), 'from_host') == (0x00, msg)
    assert rp.decode_frame(rp.encode_rmp_frame(msg), 'from_rmp') == (0xAA, msg)
    reader = rp.FrameReader('from_host')
    assert reader.feed(rp.encode_host_frame(msg)) == [msg]


angles = st.floats(-math.radians(200), math.radians(200))
int32s = st.integers(-2**31, 2**31 - 1)


@settings(max_examples=200, deadline=None)
@given(angles, angles, angles, angles, st.floats(-3.5, 3.5), st.floats(-3.5, 3.5), angles,
       int32s, int32s, int32s, int32s, st.floats(-20, 20), st.integers(0, 3),
       st.integers(0, 2), st.floats(1.4, 800), st.floats(0, 16000), st.floats(-3.5, 3.5),
       st.integers(0, 0xFFFF), st.integers(0, 0xFFFF))
def test_status_roundtrip(pitch, pitch_rate, roll, roll_rate, left, right, yaw_rate,
                          lc, rc, fc, yc, torque, mode, gain, ui, base, cmd_v, faults, word):
    s = rp.RmpStatus(pitch=pitch, pitch_rate=pitch_rate, roll=roll, roll_rate=roll_rate,
                     left_wheel_speed=left, right_wheel_speed=right, yaw_rate=yaw_rate,
                     left_wheel_counts=lc, right_wheel_counts=rc, fore_aft_counts=fc,
                     yaw_counts=yc, left_torque=torque, right_torque=-torque,
                     operational_mode=mode, gain_schedule=gain, ui_battery_voltage=ui,
                     powerbase_battery_voltage=base, commanded_velocity=cmd_v,
                     commanded_yaw_rate=yaw_rate, fault_status=faults, mode_status=word)
    decoder = rp.StatusDecoder(RMP200)
    out = [r for r in map(decoder.feed, rp.encode_status_cycle(s, RMP200)) if r is not None]
    assert len(out) == 1 and not out[0].has_cu_status   # 0x0680 comes after the cycle
    out = [r for r in map(decoder.feed, rp.encode_status_cycle(s, RMP200)) if r is not None]
    assert len(out) == 1 and out[0].has_cu_status
    d = out[0]
    ang = math.radians(0.5 / 7.8) + 1e-9
    for name in ('pitch', 'pitch_rate', 'roll', 'roll_rate', 'yaw_rate', 'commanded_yaw_rate'):
        assert abs(getattr(d, name) - getattr(s, name)) <= ang, name
    vel = 0.5 / 332 + 1e-9
    for name in ('left_wheel_speed', 'right_wheel_speed', 'commanded_velocity'):
        assert abs(getattr(d, name) - getattr(s, name)) <= vel, name
    assert (d.left_wheel_counts, d.right_wheel_counts, d.fore_aft_counts, d.yaw_counts) == \
        (lc, rc, fc, yc)
    assert abs(d.left_torque - torque) <= 0.5 / 1094 + 1e-9
    assert (d.operational_mode, d.gain_schedule) == (mode, gain)
    assert abs(d.ui_battery_voltage - ui) <= 0.0125 / 2 + 1e-9
    assert abs(d.powerbase_battery_voltage - base) <= 0.125 + 1e-9
    assert (d.fault_status, d.mode_status) == (faults, word)


# --- stream reader -----------------------------------------------------------------------------
def _valid_windows(data: bytes) -> list:
    """Every 18-byte window of data that is a valid RMP -> host frame, as messages."""
    out = []
    for i in range(len(data) - rp.FRAME_LEN + 1):
        try:
            out.append((i, rp.decode_frame(data[i:i + rp.FRAME_LEN])[1]))
        except rp.ProtocolError:
            pass
    return out


def _feed_in_chunks(reader, data, cuts):
    out = []
    last = 0
    for cut in sorted({c % (len(data) + 1) for c in cuts}) + [len(data)]:
        out += reader.feed(data[last:cut])
        last = cut
    return out


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=600), st.lists(st.integers(0, 10000), max_size=8))
def test_fuzz_random_bytes_no_exception_no_phantom(data, cuts):
    reader = rp.FrameReader()
    out = _feed_in_chunks(reader, data, cuts)
    valid = [m for _, m in _valid_windows(data)]
    # every message returned is a valid frame that really is in the input, in order
    it = iter(valid)
    assert all(any(m == v for v in it) for m in out)
    st_ = reader.stats
    assert st_.garbage_bytes + rp.FRAME_LEN * (st_.frames + st_.channel_b) + reader.pending() \
        == st_.bytes_in == len(data)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.binary(max_size=40).map(lambda b: b.replace(b'\xf0', b'')),
                          st.integers(0, 0x7FF), st.binary(min_size=8, max_size=8)),
                min_size=1, max_size=12),
       st.lists(st.integers(0, 10000), max_size=8))
def test_resynchronises_after_garbage(parts, cuts):
    stream = b''
    expected = []
    for garbage, can_id, payload in parts:
        msg = rp.CanMessage(can_id, payload)
        stream += garbage + rp.encode_rmp_frame(msg)
        expected.append(msg)
    reader = rp.FrameReader()
    assert _feed_in_chunks(reader, stream, cuts) == expected
    assert reader.stats.garbage_bytes == sum(len(g) for g, _, _ in parts)


def test_frame_ending_in_header_byte_is_not_garbage():
    msg = rp.CanMessage(278, b'\x0c\x15\x1c/\x83\xb7\xc7\xcc')   # checksum is 0xF0
    frame = rp.encode_rmp_frame(msg)
    assert frame[-1] == 0xF0
    reader = rp.FrameReader()
    assert reader.feed(frame) == [msg]
    assert reader.stats.garbage_bytes == 0 and reader.pending() == 0


def test_bad_checksum_and_channel_b():
    a = rp.encode_rmp_frame(rp.CanMessage(0x0401, bytes(8)))
    b = rp.encode_rmp_frame(rp.CanMessage(0x0402, bytes(range(8))))
    corrupt = bytearray(a)
    corrupt[12] ^= 0x40
    other = rp.encode_rmp_frame(rp.CanMessage(0x0403, bytes(8)), channel=rp.CHANNEL_B)
    reader = rp.FrameReader()
    out = reader.feed(b'\xf0\x55\x00garbage' + bytes(corrupt) + other + b)
    assert out == [rp.CanMessage(0x0402, bytes(range(8)))]
    assert reader.stats.bad_checksum >= 1
    assert reader.stats.channel_b == 1
    assert reader.stats.frames == 1
    keep_b = rp.FrameReader(keep_channel_b=True)
    assert keep_b.feed(other) == [rp.CanMessage(0x0403, bytes(8))]


def test_host_reader_reads_what_the_driver_writes():
    reader = rp.FrameReader('from_host')
    msgs = [rp.command_message(0.3 * i, -0.1 * i, RMP200) for i in range(5)]
    stream = b''.join(b'\x00\xf0' + rp.encode_host_frame(m) for m in msgs)
    assert reader.feed(stream) == msgs
