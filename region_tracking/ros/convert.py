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
Every message <-> core conversion of the nodes, written once.

Poses (geometry_msgs/Pose <-> :class:`~region_tracking.core.geometry.Pose2D`), stamps
(builtin_interfaces/Time <-> seconds, "a zero stamp means now"), the row-major 6x6
covariances of Odometry / PoseWithCovariance (x, y, z, roll, pitch, yaw) and
TwistWithCovariance (vx, vy, vz, wx, wy, wz), grids (nav_msgs/OccupancyGrid <->
:class:`~region_tracking.core.grid.Grid` cells and
:class:`~region_tracking.core.occupancy.OccupancyMap`), and the messages of a base driver
(wheel odometry, a tilt IMU, sensor_msgs/BatteryState with NaN for what is not measured).
"""

from __future__ import annotations

import array
import functools
import math
from typing import Optional, Sequence

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose
from nav_msgs.msg import OccupancyGrid, Odometry
import numpy as np
from region_tracking.core.geometry import (Pose2D, quaternion_from_rpy, quaternion_from_yaw,
                                           yaw_from_quaternion)
from region_tracking.core.grid import Grid
from region_tracking.core.occupancy import OccupancyMap
from sensor_msgs.msg import BatteryState, Imu

#: A quaternion whose norm is farther than this from 1 is not a usable orientation.
QUATERNION_TOLERANCE = 0.1


# -- poses ------------------------------------------------------------------------------
def set_pose(msg: Pose, x: float, y: float, yaw: float) -> Pose:
    """Fill a geometry_msgs/Pose in place with a planar pose (z = 0, rotation about z)."""
    msg.position.x, msg.position.y = float(x), float(y)
    o = msg.orientation
    o.x, o.y, o.z, o.w = quaternion_from_yaw(float(yaw))
    return msg


def pose_msg(x: float, y: float, yaw: float) -> Pose:
    """Return a geometry_msgs/Pose of a planar pose."""
    return set_pose(Pose(), x, y, yaw)


def pose_from_2d(pose: Pose2D) -> Pose:
    """Return the geometry_msgs/Pose of a Pose2D."""
    return pose_msg(pose.x, pose.y, pose.yaw)


def pose_2d(msg: Pose) -> Pose2D:
    """Return the Pose2D of a geometry_msgs/Pose (yaw from the quaternion as given)."""
    q = msg.orientation
    return Pose2D(float(msg.position.x), float(msg.position.y),
                  yaw_from_quaternion(q.x, q.y, q.z, q.w))


def checked_yaw(msg: Pose) -> float:
    """Yaw of a geometry_msgs/Pose orientation, NaN when it is not a usable quaternion."""
    q = msg.orientation
    norm = math.sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w)
    if not math.isfinite(norm) or abs(norm - 1.0) > QUATERNION_TOLERANCE:
        return math.nan
    return yaw_from_quaternion(q.x / norm, q.y / norm, q.z / norm, q.w / norm)


# -- stamps -----------------------------------------------------------------------------
def seconds(stamp: Time) -> float:
    """Return a builtin_interfaces/Time in seconds."""
    return (int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)) * 1e-9


def stamp(value: float) -> Time:
    """Return the builtin_interfaces/Time of value seconds (nanoseconds rounded)."""
    sec = int(math.floor(value))
    return Time(sec=sec, nanosec=min(int(round((value - sec) * 1e9)), 999_999_999))


def clock_seconds(clock) -> float:
    """Return the time of an rclpy Clock (e.g. node.get_clock()) in seconds."""
    return clock.now().nanoseconds * 1e-9


def is_zero(value: Time) -> bool:
    """Return True for a zero stamp (sec = nanosec = 0): by convention "now"."""
    return value.sec == 0 and value.nanosec == 0


def stamp_or_now(value: Time, now: float) -> float:
    """Return a stamp in seconds, or now (s) when it is zero ("a zero stamp means now")."""
    return now if is_zero(value) else seconds(value)


# -- covariances ------------------------------------------------------------------------
def diagonal_covariance(variances: Sequence[float]) -> list[float]:
    """Return the row-major 6x6 covariance with these 6 variances on the diagonal."""
    values = [0.0] * 36
    for i, v in enumerate(variances):
        values[7 * i] = float(v)
    return values


def covariance_from(matrix: np.ndarray, index: Sequence[Optional[int]],
                    fill: float) -> np.ndarray:
    """
    Return the row-major 6x6 covariance (36,) of a state covariance matrix.

    index[i] is the row of matrix for message axis i (None: not estimated, which gets the
    variance fill on the diagonal and no correlation).
    """
    into, take, unset = _covariance_layout(tuple(index))
    out = np.zeros(36)
    out[into] = np.asarray(matrix, dtype=float)[take]
    out[unset] = fill
    return out


@functools.lru_cache(maxsize=64)
def _covariance_layout(index: tuple) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray],
                                              np.ndarray]:
    """Return covariance_from's flat targets, the (row, column) it takes, the fill cells."""
    axes = np.array([i for i, a in enumerate(index) if a is not None], dtype=np.intp)
    rows = np.array([a for a in index if a is not None], dtype=np.intp)
    into = (axes[:, None] * 6 + axes[None, :]).reshape(-1)
    take = (np.repeat(rows, len(rows)), np.tile(rows, len(rows)))
    unset = np.array([i * 7 for i, a in enumerate(index) if a is None], dtype=np.intp)
    return into, take, unset


def xy_covariance(covariance: Sequence[float]) -> np.ndarray:
    """Return the 2x2 (x, y) block of a row-major 6x6 covariance."""
    return np.array(covariance, dtype=float).reshape(6, 6)[:2, :2]


# -- grids ------------------------------------------------------------------------------
def grid_msg(grid: Grid, cells: np.ndarray, frame: str, when: Time) -> OccupancyGrid:
    """Return a nav_msgs/OccupancyGrid of grid with cells (int8, (ny, nx), row = y)."""
    msg = OccupancyGrid()
    msg.header.stamp = when
    msg.header.frame_id = frame
    msg.info.map_load_time = when
    msg.info.resolution = float(grid.resolution)
    msg.info.width, msg.info.height = grid.nx, grid.ny
    msg.info.origin.position.x, msg.info.origin.position.y = float(grid.xmin), float(grid.ymin)
    msg.info.origin.orientation.w = 1.0
    msg.data = array.array('b', np.asarray(cells, dtype=np.int8).tobytes())
    return msg


def occupancy_from_msg(msg: OccupancyGrid) -> OccupancyMap:
    """
    Return the OccupancyMap of a nav_msgs/OccupancyGrid (values >= 50 occupied, -1 free).

    Raises ValueError for a map the planner cannot use: a non-finite or rotated origin, a
    non-positive resolution, or data of the wrong length.
    """
    info = msg.info
    origin, q = info.origin.position, info.origin.orientation
    if not all(math.isfinite(v) for v in (origin.x, origin.y, info.resolution)):
        raise ValueError('non-finite origin or resolution')
    if info.resolution <= 0.0 or info.width == 0 or info.height == 0:
        raise ValueError(f'empty map ({info.width} x {info.height} at {info.resolution} m)')
    if abs(yaw_from_quaternion(q.x, q.y, q.z, q.w)) > 1e-6:
        raise ValueError('rotated map origin (only axis-aligned maps are supported)')
    if len(msg.data) != info.width * info.height:
        raise ValueError(f'{len(msg.data)} cells for a {info.width} x {info.height} map')
    grid = Grid(origin.x, origin.y, origin.x + info.width * info.resolution,
                origin.y + info.height * info.resolution, info.resolution)
    return OccupancyMap.from_values(grid, np.asarray(msg.data, dtype=np.int8))


# -- a base driver's messages -----------------------------------------------------------------
#: Variance of an Imu orientation axis that is not measured (the tilt IMU's yaw).
UNMEASURED_VARIANCE = 1e6


def wheel_odometry_msg(pose: Pose2D, speed: float, yaw_rate: float, when: Time, frame: str,
                       child_frame: str, pose_variances: Sequence[float],
                       twist_variances: Sequence[float]) -> Odometry:
    """Return nav_msgs/Odometry of a planar base: pose in frame, twist in child_frame."""
    msg = Odometry()
    msg.header.stamp = when
    msg.header.frame_id = frame
    msg.child_frame_id = child_frame
    set_pose(msg.pose.pose, pose.x, pose.y, pose.yaw)
    msg.pose.covariance = diagonal_covariance(pose_variances)
    msg.twist.twist.linear.x = float(speed)
    msg.twist.twist.angular.z = float(yaw_rate)
    msg.twist.covariance = diagonal_covariance(twist_variances)
    return msg


def tilt_imu_msg(roll: float, pitch: float, rates: Sequence[float], when: Time, frame: str,
                 tilt_stddev: float, rate_stddev: float) -> Imu:
    """
    Return sensor_msgs/Imu of an IMU that measures roll, pitch and the three rates.

    Its yaw is not measured (orientation yaw variance UNMEASURED_VARIANCE) and it gives no
    linear acceleration (covariance element 0 = -1, as the message definition says).
    """
    msg = Imu()
    msg.header.stamp = when
    msg.header.frame_id = frame
    q = quaternion_from_rpy(roll, pitch, 0.0)
    msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w = q
    var = tilt_stddev ** 2
    msg.orientation_covariance = [var, 0.0, 0.0, 0.0, var, 0.0, 0.0, 0.0, UNMEASURED_VARIANCE]
    msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = (
        float(r) for r in rates)
    rate_var = rate_stddev ** 2
    msg.angular_velocity_covariance = [rate_var, 0.0, 0.0, 0.0, rate_var, 0.0,
                                       0.0, 0.0, rate_var]
    msg.linear_acceleration_covariance = [-1.0] + [0.0] * 8
    return msg


def battery_msg(voltage: float, empty_voltage: float, full_voltage: float, when: Time,
                frame: str, location: str) -> BatteryState:
    """
    Return sensor_msgs/BatteryState of a pack of which only the voltage is measured.

    percentage is the voltage's place between empty_voltage (0) and full_voltage (1),
    clamped; temperature, current, charge, capacity and design_capacity are NaN (the
    message's "unmeasured"); status, health and technology are UNKNOWN.
    """
    msg = BatteryState()
    msg.header.stamp = when
    msg.header.frame_id = frame
    msg.voltage = float(voltage)
    span = full_voltage - empty_voltage
    fraction = (voltage - empty_voltage) / span if span > 0 else 0.0
    msg.percentage = float(max(0.0, min(1.0, fraction)))
    msg.temperature = math.nan
    msg.current = math.nan
    msg.charge = math.nan
    msg.capacity = math.nan
    msg.design_capacity = math.nan
    msg.power_supply_status = BatteryState.POWER_SUPPLY_STATUS_UNKNOWN
    msg.power_supply_health = BatteryState.POWER_SUPPLY_HEALTH_UNKNOWN
    msg.power_supply_technology = BatteryState.POWER_SUPPLY_TECHNOLOGY_UNKNOWN
    msg.present = True
    msg.location = location
    return msg
