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

"""RMP odometry with int32 wrap-around, and the shaping of motion commands."""

import math

from hypothesis import given, settings, strategies as st
import pytest
from region_tracking.core import rmp_protocol as rp
from region_tracking.core.rmp_kinematics import CommandShaper, int32_delta, slew, WheelOdometry
from region_tracking.sim.rmp_base_model import RmpEmulator

RMP200 = rp.rmp_type('rmp200')


def test_int32_delta_across_wrap():
    assert int32_delta(-2**31, 2**31 - 1) == 1
    assert int32_delta(2**31 - 1, -2**31) == -1
    assert int32_delta(5, 3) == 2 and int32_delta(3, 5) == -2


@settings(deadline=None)
@given(st.integers(-2**31, 2**31 - 1), st.integers(-2**20, 2**20))
def test_int32_delta_property(start, step):
    assert int32_delta(rp.to_int32(start + step), start) == step


def _drive(emu, odo, velocity, yaw_rate, seconds, t0=0.0, dt=0.01, poses=None):
    t = t0
    decoder = rp.StatusDecoder(RMP200)
    while t < t0 + seconds - 1e-9:
        t += dt
        emu.handle(rp.command_message(velocity, yaw_rate, RMP200), t)
        emu.step(t)
        status = [s for s in map(decoder.feed, emu.status_cycle()) if s is not None][0]
        odo.update(status.left_wheel_counts, status.right_wheel_counts, status.yaw_counts)
        if poses is not None:
            poses.append((t, odo.pose))
    return t


@pytest.mark.parametrize('initial', [0, 2**31 - 20000, -2**31 + 5])
def test_odometry_straight_line_through_the_wrap(initial):
    emu = RmpEmulator(RMP200, initial_counts=initial)
    odo = WheelOdometry(RMP200)
    _drive(emu, odo, 0.5, 0.0, 4.0)
    # 0.5 m/s for 4 s, after an acceleration ramp of 0.25 s at 2 m/s^2: 2 - 0.0625 m
    assert odo.pose.x == pytest.approx(2.0 - 0.0625, abs=0.01)
    assert odo.pose.y == pytest.approx(0.0, abs=1e-6)
    assert odo.rebaselines == 0


def test_odometry_circle_matches_the_geometry():
    emu = RmpEmulator(RMP200)
    odo = WheelOdometry(RMP200)
    poses = []
    _drive(emu, odo, 0.5, 0.5, 8.0, poses=poses)
    assert odo.pose.yaw == pytest.approx(
        math.remainder(emu.yaw / RMP200.counts_per_rad, 2 * math.pi), abs=1e-3)
    # Once both ramps are over, every pose lies on one circle of the commanded radius:
    # the centre seen from each pose (radius to its left) is the same point.
    radius = (166 / 332) / math.radians(223 / 7.8)     # the quantised command
    centres = [(p.x - radius * math.sin(p.yaw), p.y + radius * math.cos(p.yaw))
               for t, p in poses if t > 0.5]
    cx = sum(c[0] for c in centres) / len(centres)
    cy = sum(c[1] for c in centres) / len(centres)
    assert max(math.hypot(x - cx, y - cy) for x, y in centres) < 0.005
    assert math.hypot(cx, cy - radius) < 0.05          # near (0, R): it started at the origin


def test_integrator_reset_is_a_rebaseline_not_a_jump():
    odo = WheelOdometry(RMP200)
    odo.update(0, 0, 0)
    odo.update(3321, 3321, 0)            # 0.1 m
    odo.update(3321 + 10 * 33215, 3321 + 10 * 33215, 0)   # 10 m in one cycle: a reset
    assert odo.pose.x == pytest.approx(0.1, abs=1e-4)
    assert odo.rebaselines == 1
    odo.update(3321 + 10 * 33215 + 3321, 3321 + 10 * 33215 + 3321, 0)
    assert odo.pose.x == pytest.approx(0.2, abs=1e-4)
    odo.reset()
    odo.update(0, 0, 0)
    assert odo.pose.x == 0.0


def test_slew():
    assert slew(0.0, 1.0, 2.0, 0.1) == pytest.approx(0.2)
    assert slew(1.0, 0.0, 2.0, 0.1) == pytest.approx(0.8)
    assert slew(0.95, 1.0, 2.0, 0.1) == 1.0


def test_shaper_refuses_non_finite_and_clamps():
    shaper = CommandShaper(1.0, 1.0, 100.0, 100.0, 0.5)
    assert shaper.request(math.nan, 0.0, 0.0) is not None
    assert shaper.request(0.0, math.inf, 0.0) is not None
    assert shaper.step(0.0).linear == 0.0
    assert shaper.request(5.0, -5.0, 0.0) is None
    shaper.step(0.0)
    out = shaper.step(0.4)
    assert (out.linear, out.angular) == (1.0, -1.0)


def test_shaper_acceleration_limit_and_timeout():
    shaper = CommandShaper(2.0, 2.0, 1.0, 2.0, 0.5)
    shaper.step(0.0)
    speeds = []
    for i in range(1, 9):
        t = 0.05 * i
        shaper.request(1.0, 1.0, t)
        speeds.append(shaper.step(t))
    assert speeds[-1].linear == pytest.approx(0.4)     # 1 m/s^2 for 0.4 s
    assert speeds[-1].angular == pytest.approx(0.8)    # 2 rad/s^2 for 0.4 s
    assert not speeds[-1].timed_out
    late = shaper.step(0.4 + 0.51)                      # no request for > motor_timeout
    assert (late.linear, late.angular, late.timed_out) == (0.0, 0.0, True)


def test_shaper_disable_and_stop():
    shaper = CommandShaper(1.0, 1.0, 100.0, 100.0, 0.5)
    shaper.step(0.0)
    shaper.request(0.5, 0.0, 0.0)
    assert shaper.step(0.1).linear == 0.5
    shaper.set_enabled(False)
    assert shaper.step(0.15).linear == 0.0
    assert shaper.request(0.5, 0.0, 0.2) is not None
    assert shaper.step(0.2).linear == 0.0
    shaper.set_enabled(True)
    assert shaper.request(0.5, 0.0, 0.3) is None
    assert shaper.step(0.35).linear == 0.5
    shaper.stop()
    assert shaper.step(0.4).linear == 0.0
