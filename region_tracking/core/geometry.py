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
Planar geometry shared by every module: poses, angles, quaternions, frame changes.

REP 103: metres, radians, ENU, yaw 0 = east (+x), counter-clockwise positive.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Iterable

import numpy as np


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: position (m) and heading yaw (rad) in some frame."""

    x: float
    y: float
    yaw: float = 0.0

    def is_finite(self) -> bool:
        """Return True when every field is a finite number."""
        return all(math.isfinite(v) for v in (self.x, self.y, self.yaw))

    def as_array(self) -> np.ndarray:
        """Return [x, y, yaw] as a float array."""
        return np.array([self.x, self.y, self.yaw], dtype=float)


def wrap_angle(angle: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rotation about +z) of a unit quaternion, ZYX convention."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """Return the unit quaternion (x, y, z, w) of a pure rotation by yaw about +z."""
    half = 0.5 * yaw
    return 0.0, 0.0, math.sin(half), math.cos(half)


def quaternion_from_rpy(roll: float, pitch: float,
                        yaw: float) -> tuple[float, float, float, float]:
    """Return the unit quaternion (x, y, z, w) of roll about x, pitch about y, yaw about z."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def to_global(pose: Pose2D, local_xy: np.ndarray | Iterable[Iterable[float]]) -> np.ndarray:
    """
    Transform points given in the frame of pose (x forward, y left) into pose's parent frame.

    local_xy is an (N, 2) array; returns an (N, 2) array.
    """
    pts = np.asarray(local_xy, dtype=float).reshape(-1, 2)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    rot = np.array([[c, -s], [s, c]])
    return pts @ rot.T + np.array([pose.x, pose.y])


def to_local(pose: Pose2D, global_xy: np.ndarray | Iterable[Iterable[float]]) -> np.ndarray:
    """Transform points from pose's parent frame into the frame of pose (inverse of to_global)."""
    pts = np.asarray(global_xy, dtype=float).reshape(-1, 2)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    rot = np.array([[c, -s], [s, c]])
    return (pts - np.array([pose.x, pose.y])) @ rot


def compose(parent: Pose2D, child: Pose2D) -> Pose2D:
    """Return child (given in parent's frame) expressed in parent's own parent frame."""
    (x, y), = to_global(parent, [[child.x, child.y]])
    return Pose2D(float(x), float(y), wrap_angle(parent.yaw + child.yaw))


def inverse(pose: Pose2D) -> Pose2D:
    """Return the inverse transform: the parent frame's pose expressed in the frame of pose."""
    (x, y), = to_local(pose, [[0.0, 0.0]])
    return Pose2D(float(x), float(y), wrap_angle(-pose.yaw))


def parent_of_odometry(map_base: Pose2D, odom_base: Pose2D) -> Pose2D:
    """
    Return the odom frame's pose in map (REP 105 map -> odom) from two poses of one base.

    map_base is the base in map (the localizer's estimate), odom_base the base in odom
    (wheel odometry) at the same time: map -> odom = map -> base composed with base -> odom.
    """
    return compose(map_base, inverse(odom_base))
