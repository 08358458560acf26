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

"""Planar geometry and geodesy helpers shared by every module."""

import math

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest
from region_tracking.core.frames import FrameConfig, Frames, prefixed
from region_tracking.core.geodesy import Datum, enu_from_geodetic, geodetic_from_enu
from region_tracking.core.geometry import (compose, inverse, parent_of_odometry, Pose2D,
                                           quaternion_from_rpy, quaternion_from_yaw, to_global,
                                           to_local, wrap_angle, yaw_from_quaternion)

angles = st.floats(-10.0, 10.0)
coords = st.floats(-1e4, 1e4)


@given(angles)
def test_quaternion_yaw_roundtrip(yaw):
    assert math.isclose(wrap_angle(yaw_from_quaternion(*quaternion_from_yaw(yaw))),
                        wrap_angle(yaw), abs_tol=1e-9) or \
        math.isclose(abs(wrap_angle(yaw)), math.pi, abs_tol=1e-9)


@given(angles)
def test_wrap_angle_range(angle):
    wrapped = wrap_angle(angle)
    assert -math.pi <= wrapped < math.pi
    assert math.isclose(math.cos(wrapped), math.cos(angle), abs_tol=1e-9)


def test_target_ahead_of_robot_facing_north():
    robot = Pose2D(10.0, 0.0, math.pi / 2)
    np.testing.assert_allclose(to_global(robot, [[5.0, 0.0]]), [[10.0, 5.0]], atol=1e-12)


@given(coords, coords, angles, coords, coords)
def test_local_global_roundtrip(x, y, yaw, px, py):
    pose = Pose2D(x, y, yaw)
    back = to_local(pose, to_global(pose, [[px, py]]))
    np.testing.assert_allclose(back, [[px, py]], atol=1e-6)


def test_compose():
    pose = compose(Pose2D(1.0, 2.0, math.pi / 2), Pose2D(1.0, 0.0, 0.5))
    assert pose.x == pytest.approx(1.0) and pose.y == pytest.approx(3.0)
    assert pose.yaw == pytest.approx(math.pi / 2 + 0.5)


def test_enu_roundtrip_and_scale():
    datum = Datum(34.0205, -118.2856, 60.0)
    lat, lon, alt = geodetic_from_enu(datum, 30.0, -40.0)
    east, north, up = enu_from_geodetic(datum, lat, lon, alt)
    assert (east, north, up) == pytest.approx((30.0, -40.0, 0.0), abs=1e-6)
    # One arc-second of latitude is about 30.8 m.
    _, north, _ = enu_from_geodetic(datum, datum.latitude + 1.0 / 3600.0, datum.longitude)
    assert north == pytest.approx(30.8, abs=0.3)


def test_nan_altitude_is_datum_altitude():
    datum = Datum(34.0, -118.0, 100.0)
    lat, lon, _ = geodetic_from_enu(datum, 5.0, 5.0)
    assert enu_from_geodetic(datum, lat, lon, math.nan)[2] == pytest.approx(0.0, abs=1e-3)


@pytest.mark.parametrize('bad', [(91.0, 0.0), (0.0, 181.0), (math.nan, 0.0)])
def test_bad_datum_refused(bad):
    with pytest.raises(ValueError):
        Datum(*bad)


@given(st.floats(-3.0, 3.0), st.floats(-1.5, 1.5), angles)
def test_quaternion_from_rpy_is_unit_and_matches_yaw(roll, pitch, yaw):
    q = quaternion_from_rpy(roll, pitch, yaw)
    assert math.isclose(sum(v * v for v in q), 1.0, abs_tol=1e-9)
    np.testing.assert_allclose(quaternion_from_rpy(0.0, 0.0, yaw), quaternion_from_yaw(yaw),
                               atol=1e-12)
    # Rotating x by pitch about y tilts it down: z = -sin(pitch) (right-handed).
    x, y, z, w = quaternion_from_rpy(0.0, pitch, 0.0)
    assert math.isclose(2.0 * (x * z - w * y), -math.sin(pitch), abs_tol=1e-9)


@given(coords, coords, angles, coords, coords, angles)
def test_map_to_odom_composes_back_to_the_map_pose(x, y, yaw, ox, oy, oyaw):
    """REP 105: (map -> odom) composed with (odom -> base) is the base's pose in map."""
    map_base, odom_base = Pose2D(x, y, yaw), Pose2D(ox, oy, oyaw)
    back = compose(parent_of_odometry(map_base, odom_base), odom_base)
    assert back.x == pytest.approx(x, abs=1e-6) and back.y == pytest.approx(y, abs=1e-6)
    assert math.isclose(wrap_angle(back.yaw - yaw), 0.0, abs_tol=1e-9)
    identity = compose(map_base, inverse(map_base))
    assert abs(identity.x) < 1e-6 and abs(identity.y) < 1e-6 and abs(identity.yaw) < 1e-9


def test_robot_frames_carry_the_namespace():
    frames = Frames.of(FrameConfig(), '/robot1')
    assert (frames.world, frames.odom, frames.base, frames.laser) == \
        ('map', 'robot1/odom', 'robot1/base_link', 'robot1/laser')
    assert Frames.of(FrameConfig(), '/').base == 'base_link'
    assert prefixed('other/base_link', '/robot1') == 'other/base_link'
    with pytest.raises(ValueError):
        FrameConfig(base_frame='map').validate()
    with pytest.raises(ValueError):
        FrameConfig(odom_frame='').validate()
