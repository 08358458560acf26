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

"""ros/convert.py: message <-> core conversions (message classes only, no running ROS)."""

import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.time import Time as RclpyTime
from region_tracking.core.geometry import Pose2D
from region_tracking.ros import convert


@pytest.mark.parametrize('yaw', [0.0, 0.3, -2.0, math.pi - 1e-9, 3.0])
def test_pose_round_trip(yaw):
    msg = convert.pose_msg(1.5, -2.0, yaw)
    assert isinstance(msg, Pose) and msg.position.z == 0.0
    back = convert.pose_2d(msg)
    assert (back.x, back.y) == (1.5, -2.0)
    assert math.isclose(math.remainder(back.yaw - yaw, 2 * math.pi), 0.0, abs_tol=1e-12)
    assert convert.pose_from_2d(Pose2D(1.5, -2.0, yaw)) == msg
    assert math.isclose(convert.checked_yaw(msg), back.yaw)
    odom = Odometry()
    convert.set_pose(odom.pose.pose, 1.5, -2.0, yaw)
    assert odom.pose.pose == msg


def test_checked_yaw_refuses_unusable_quaternions():
    msg = Pose()
    msg.orientation.w = 0.0
    assert math.isnan(convert.checked_yaw(msg))
    msg.orientation.w = math.nan
    assert math.isnan(convert.checked_yaw(msg))
    msg.orientation.w = 1.05            # nearly unit: normalised
    assert convert.checked_yaw(msg) == 0.0


@pytest.mark.parametrize('value', [0.0, 1.25, 1765000000.123456789, 3.999999999])
def test_stamp_round_trip_matches_rclpy(value):
    msg = convert.stamp(value)
    assert 0 <= msg.nanosec <= 999_999_999
    assert abs(convert.seconds(msg) - value) < 1e-6
    assert convert.seconds(msg) == RclpyTime.from_msg(msg).nanoseconds * 1e-9


def test_zero_stamp_means_now():
    assert convert.is_zero(Time())
    assert convert.stamp_or_now(Time(), 42.5) == 42.5
    assert convert.stamp_or_now(Time(sec=3, nanosec=500_000_000), 42.5) == 3.5


def test_clock_seconds():
    class Clock:
        def now(self):
            return RclpyTime(nanoseconds=2_500_000_000)
    assert convert.clock_seconds(Clock()) == 2.5


def test_covariance_builders():
    diag = convert.diagonal_covariance([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    assert len(diag) == 36 and np.array_equal(np.diag(np.reshape(diag, (6, 6))),
                                              [1, 2, 3, 4, 5, 6])
    assert sum(diag) == 21.0
    p = np.arange(16.0).reshape(4, 4)
    cov = np.reshape(convert.covariance_from(p, [0, 1, None, None, None, 3], 1e-6), (6, 6))
    assert cov[0, 1] == p[0, 1] and cov[5, 0] == p[3, 0] and cov[5, 5] == p[3, 3]
    assert cov[2, 2] == 1e-6 and cov[2, 0] == 0.0 and cov[0, 2] == 0.0
    assert np.array_equal(convert.xy_covariance(list(cov.reshape(-1))), cov[:2, :2])


def test_battery_state_says_nan_for_what_is_not_measured():
    msg = convert.battery_msg(72.0, 60.0, 80.0, Time(sec=1), 'r1/base_link', 'powerbase')
    assert msg.voltage == 72.0 and math.isclose(msg.percentage, 0.6)
    for name in ('temperature', 'current', 'charge', 'capacity', 'design_capacity'):
        assert math.isnan(getattr(msg, name)), name
    assert convert.battery_msg(90.0, 60.0, 80.0, Time(), 'b', 'p').percentage == 1.0
    assert convert.battery_msg(50.0, 60.0, 80.0, Time(), 'b', 'p').percentage == 0.0
    assert msg.header.frame_id == 'r1/base_link' and msg.location == 'powerbase'


def test_driver_odometry_and_imu_carry_the_given_covariances():
    odom = convert.wheel_odometry_msg(Pose2D(1.0, 2.0, 0.5), 0.7, -0.2, Time(sec=2), 'odom',
                                      'base_link', [1, 2, 3, 4, 5, 6], [6, 5, 4, 3, 2, 1])
    assert np.array_equal(np.diag(np.reshape(odom.pose.covariance, (6, 6))), [1, 2, 3, 4, 5, 6])
    assert np.array_equal(np.diag(np.reshape(odom.twist.covariance, (6, 6))), [6, 5, 4, 3, 2, 1])
    assert (odom.twist.twist.linear.x, odom.twist.twist.angular.z) == (0.7, -0.2)
    assert (odom.header.frame_id, odom.child_frame_id) == ('odom', 'base_link')
    imu = convert.tilt_imu_msg(0.0, 0.0, (0.1, 0.2, 0.3), Time(), 'base_link', 0.01, 0.02)
    assert math.isclose(imu.orientation_covariance[0], 1e-4)
    assert imu.orientation_covariance[8] == convert.UNMEASURED_VARIANCE
    assert math.isclose(imu.angular_velocity_covariance[8], 4e-4)
    assert imu.angular_velocity.z == 0.3 and imu.linear_acceleration_covariance[0] == -1.0
