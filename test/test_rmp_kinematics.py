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

"""RMP odometry with int32 wrap-around; the shaping of motion commands (step: preview, commit)."""

import math

from hypothesis import given, settings, strategies as st
import pytest
from region_tracking.core import rmp_protocol as rp
from region_tracking.core.rmp_kinematics import (CommandShaper, int32_delta, slew,
                                                 StalePreviewError, WheelOdometry)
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


def _state(shaper):
    return (shaper.output, shaper._target, shaper._last_request, shaper._last_step,
            shaper.enabled, shaper.version)


def _script(shaper, commit_with_preview):
    """Run one sequence of requests, stops and steps; return the commands stepped."""
    out = []
    events = [('step', 0.0), ('req', 0.8, -0.6, 0.02), ('step', 0.05), ('step', 0.1),
              ('req', 0.3, 0.4, 0.12), ('step', 0.15), ('step', 0.2), ('step', 0.7),
              ('req', 1.0, 0.0, 0.72), ('step', 0.75), ('disable',), ('step', 0.8),
              ('enable',), ('req', 0.5, 0.5, 0.85), ('step', 0.9), ('stop',), ('step', 0.95),
              ('req', -0.5, 0.0, 1.0), ('step', 1.05), ('step', 1.6)]
    for event in events:
        if event[0] == 'step':
            if commit_with_preview:
                preview = shaper.preview(event[1])
                assert shaper.preview(event[1]) == preview       # previewing changes nothing
                out.append(shaper.commit(preview))
            else:
                out.append(shaper.step(event[1]))
        elif event[0] == 'req':
            shaper.request(*event[1:])
        elif event[0] == 'disable':
            shaper.set_enabled(False)
        elif event[0] == 'enable':
            shaper.set_enabled(True)
        else:
            shaper.stop()
    return out


def test_shaper_preview_then_commit_is_step():
    stepped = CommandShaper(1.0, 1.0, 2.0, 3.0, 0.5)
    previewed = CommandShaper(1.0, 1.0, 2.0, 3.0, 0.5)
    assert _script(stepped, False) == _script(previewed, True)
    assert _state(stepped) == _state(previewed)
    commands = _script(CommandShaper(1.0, 1.0, 2.0, 3.0, 0.5), False)
    assert any(c.linear != 0.0 for c in commands) and any(c.timed_out for c in commands)


def test_shaper_preview_changes_nothing():
    shaper = CommandShaper(1.0, 1.0, 2.0, 3.0, 0.5)
    shaper.step(0.0)
    shaper.request(1.0, 1.0, 0.0)
    shaper.step(0.05)
    before = _state(shaper)
    first = shaper.preview(0.1)
    second = shaper.preview(0.1)
    later = shaper.preview(0.9)                  # timed out there: zero, target zeroed
    assert first == second and _state(shaper) == before
    assert first.command.linear == pytest.approx(0.2)
    assert first.command.angular == pytest.approx(0.3)
    assert (later.command.linear, later.command.timed_out) == (0.0, True)
    assert later.target == (0.0, 0.0)
    assert shaper.commit(first) == first.command
    assert shaper.output == (first.command.linear, first.command.angular)
    assert shaper.version == before[-1] + 1


@pytest.mark.parametrize('change', [
    lambda s: s.request(0.1, 0.0, 0.06), lambda s: s.stop(),
    lambda s: s.set_enabled(False), lambda s: s.set_enabled(True),
    lambda s: s.configure(0.5, 0.5, 1.0, 1.0, 0.2), lambda s: s.step(0.07)])
def test_a_preview_is_stale_after_any_change(change):
    shaper = CommandShaper(1.0, 1.0, 2.0, 3.0, 0.5)
    shaper.request(1.0, 1.0, 0.0)
    shaper.step(0.05)
    preview = shaper.preview(0.1)
    change(shaper)
    with pytest.raises(StalePreviewError):
        shaper.commit(preview)
    with pytest.raises(StalePreviewError):       # a preview is committed once
        fresh = shaper.preview(0.1)
        shaper.commit(fresh)
        shaper.commit(fresh)


def test_a_refused_request_leaves_a_preview_valid():
    shaper = CommandShaper(1.0, 1.0, 2.0, 3.0, 0.5)
    shaper.request(1.0, 1.0, 0.0)
    preview = shaper.preview(0.05)
    assert shaper.request(math.nan, 0.0, 0.01) is not None
    assert shaper.commit(preview).linear == pytest.approx(0.0)   # first step: dt 0


def test_timed_out_at_is_the_step_rule():
    shaper = CommandShaper(1.0, 1.0, 2.0, 3.0, 0.5)
    assert shaper.timed_out_at(0.0)              # no request yet
    shaper.request(1.0, 0.0, 1.0)
    for t in (1.0, 1.3, 1.5, 1.5000001, 2.0):
        assert shaper.timed_out_at(t) == shaper.preview(t).command.timed_out
    assert not shaper.timed_out_at(1.5) and shaper.timed_out_at(1.5000001)
