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
A go-to-goal controller for a unicycle (differential drive, Segway RMP): pose + goal -> (v, w).

The robot turns towards the goal (proportional on the heading error, saturated at
max_turn_rate), drives forward with a speed that falls with the heading error (zero beyond
turn_in_place, so it turns on the spot instead of driving away) and with the distance left
(linear inside slow_radius), and stops inside goal_tolerance. It never reverses. Obstacle
avoidance is not its job (VFH+ is); the batch experiments use it in the empty world.
"""

from __future__ import annotations

import math

import numpy as np

from region_tracking.core.geometry import Pose2D


def drive_towards(pose: Pose2D, goal_xy, max_speed: float, max_turn_rate: float, *,
                  goal_tolerance: float = 0.25, slow_radius: float = 1.0,
                  heading_gain: float = 2.0,
                  turn_in_place: float = math.pi / 3.0) -> tuple[float, float]:
    """
    Return (v m/s, w rad/s) that drives pose towards goal_xy = (x, y).

    A non-finite pose or goal gives (0, 0): no motion that cannot be justified.
    """
    v, w = drive_towards_many(
        np.array([[pose.x, pose.y, pose.yaw]], dtype=float),
        np.asarray(goal_xy, dtype=float).reshape(1, 2), max_speed, max_turn_rate,
        goal_tolerance=goal_tolerance, slow_radius=slow_radius, heading_gain=heading_gain,
        turn_in_place=turn_in_place)
    return float(v[0]), float(w[0])


def drive_towards_many(poses: np.ndarray, goals_xy: np.ndarray, max_speed: float,
                       max_turn_rate: float, *, goal_tolerance: float = 0.25,
                       slow_radius: float = 1.0, heading_gain: float = 2.0,
                       turn_in_place: float = math.pi / 3.0) -> tuple[np.ndarray, np.ndarray]:
    """
    Vectorised :func:`drive_towards`: poses (M, 3) [x, y, yaw], goals (M, 2) -> v (M,), w (M,).

    Rows with a non-finite pose or goal get (0, 0).
    """
    if not (max_speed >= 0.0 and max_turn_rate >= 0.0):
        raise ValueError('max_speed and max_turn_rate must be >= 0')
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    goals = np.asarray(goals_xy, dtype=float).reshape(-1, 2)
    dx = goals[:, 0] - poses[:, 0]
    dy = goals[:, 1] - poses[:, 1]
    dist = np.hypot(dx, dy).tolist()
    # The rest per robot in plain floats (a team is a handful of robots); the operations are
    # those of the elementwise array code (math.atan2 and numpy's arctan2 agree bit for bit).
    v_out, w_out = [], []
    for d, ex, ey, yaw in zip(dist, dx.tolist(), dy.tolist(), poses[:, 2].tolist()):
        err = (math.atan2(ey, ex) - yaw + math.pi) % (2.0 * math.pi) - math.pi
        # NaN compares False: a non-finite pose or goal never counts as "still to go"
        if not (d >= goal_tolerance and math.isfinite(d) and math.isfinite(err)):
            v_out.append(0.0)
            w_out.append(0.0)
            continue
        align = max(1.0 - abs(err) / turn_in_place, 0.0)
        approach = min(d / slow_radius, 1.0) if slow_radius > 0.0 else 1.0
        v_out.append(max_speed * align * approach)
        w_out.append(min(max(heading_gain * err, -max_turn_rate), max_turn_rate))
    return np.array(v_out), np.array(w_out)
