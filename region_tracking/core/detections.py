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
Targets seen by an external tracker, brought into the map frame for the team broadcast.

The paper's robots broadcast "the target positions in a local coordinate system" together
with "the robot pose in the global coordinate system"; here the tracker adapter does the
transform before broadcasting, so teammates receive map-frame targets. A detection is a row
``[x, y, yaw]``; yaw may be NaN (unknown heading: it becomes 0). Robot-relative detections are
in the sensor's frame, mounted at ``sensor_offset`` (x forward, y left, yaw) on the robot.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional, Sequence

import numpy as np

from region_tracking.core.geometry import compose, Pose2D, to_global


def valid_bounds(bounds: Sequence[float]) -> bool:
    """Return True for finite [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax."""
    b = [float(v) for v in bounds]
    return len(b) == 4 and all(math.isfinite(v) for v in b) and b[0] < b[2] and b[1] < b[3]


@dataclass(frozen=True)
class DetectionResult:
    """Targets in the map frame (N, 3) [x, y, yaw] and how many were dropped, and why."""

    targets: np.ndarray
    non_finite: int = 0
    out_of_bounds: int = 0
    over_cap: int = 0

    @property
    def dropped(self) -> int:
        """Return how many targets were dropped in all."""
        return self.non_finite + self.out_of_bounds + self.over_cap


def to_map(detections: np.ndarray, robot: Optional[Pose2D],
           sensor_offset: Pose2D = Pose2D(0.0, 0.0, 0.0)) -> np.ndarray:
    """
    Return detections (N, 3) in the map frame.

    With robot None they already are; otherwise they are in the frame of the sensor mounted
    at sensor_offset on a robot at pose robot (map frame).
    """
    points = np.asarray(detections, dtype=float).reshape(-1, 3).copy()
    if robot is None or points.shape[0] == 0:
        return points
    sensor = compose(robot, sensor_offset)
    points[:, :2] = to_global(sensor, points[:, :2])
    points[:, 2] = np.arctan2(np.sin(points[:, 2] + sensor.yaw),
                              np.cos(points[:, 2] + sensor.yaw))
    return points


def select_targets(targets_map: np.ndarray, bounds: Sequence[float], max_targets: int,
                   reference: Optional[tuple[float, float]] = None) -> DetectionResult:
    """
    Drop non-finite and out-of-bounds targets, then keep at most max_targets of the rest.

    Bounds are inclusive. Over the cap the targets nearest reference (the robot) are kept,
    in their original order; without a reference the first ones are. An unknown (NaN) yaw
    becomes 0.
    """
    points = np.asarray(targets_map, dtype=float).reshape(-1, 3).copy()
    finite = np.isfinite(points[:, 0]) & np.isfinite(points[:, 1])
    points = points[finite]
    xmin, ymin, xmax, ymax = (float(v) for v in bounds)
    inside = ((points[:, 0] >= xmin) & (points[:, 0] <= xmax)
              & (points[:, 1] >= ymin) & (points[:, 1] <= ymax))
    points = points[inside]
    points[~np.isfinite(points[:, 2]), 2] = 0.0
    over = max(0, points.shape[0] - max(0, int(max_targets)))
    if over:
        if reference is not None and all(math.isfinite(v) for v in reference):
            distance = np.hypot(points[:, 0] - reference[0], points[:, 1] - reference[1])
            keep = np.sort(np.argsort(distance, kind='stable')[:points.shape[0] - over])
            points = points[keep]
        else:
            points = points[:points.shape[0] - over]
    return DetectionResult(points, int(np.count_nonzero(~finite)),
                           int(np.count_nonzero(~inside)), over)


def detections_to_targets(detections: np.ndarray, robot: Optional[Pose2D],
                          bounds: Sequence[float], max_targets: int,
                          sensor_offset: Pose2D = Pose2D(0.0, 0.0, 0.0),
                          reference: Optional[tuple[float, float]] = None
                          ) -> DetectionResult:
    """
    Transform detections into the map frame (see :func:`to_map`), then filter and cap them.

    The reference for the cap defaults to the robot's position when robot is given.
    """
    if reference is None and robot is not None:
        reference = (robot.x, robot.y)
    return select_targets(to_map(detections, robot, sensor_offset), bounds, max_targets,
                          reference)


class TargetSet:
    """
    The targets the robot tracks now: the latest detection set, until it is too old.

    A tracker publishes its whole current set in each message, so a new set replaces the
    previous one; a set whose stamp is older than timeout seconds is no longer current.
    """

    def __init__(self, timeout: float):
        self.timeout = timeout
        self._t: Optional[float] = None
        self._targets = np.zeros((0, 3))

    def update(self, t: float, targets: np.ndarray) -> bool:
        """Replace the set with targets seen at time t, unless t is older than the current."""
        if not math.isfinite(t) or (self._t is not None and t < self._t):
            return False
        self._t = t
        self._targets = np.asarray(targets, dtype=float).reshape(-1, 3).copy()
        return True

    def current(self, now: float) -> np.ndarray:
        """Return the targets (N, 3) current at time now (empty when none or too old)."""
        if self._t is None or now - self._t > self.timeout:
            return np.zeros((0, 3))
        return self._targets.copy()

    def clear(self) -> None:
        """Forget the current set."""
        self._t = None
        self._targets = np.zeros((0, 3))
