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
A short history of the robot's pose, to look up where it was when a detection was made.

Poses are kept for ``duration`` seconds behind the newest one. A lookup between two stored
poses interpolates linearly in position and along the shorter arc in yaw; a lookup after the
newest pose holds it for at most ``max_extrapolation`` seconds (a detection stamped a little
after the last odometry message is normal); anything else has no answer.
"""

from __future__ import annotations

import bisect
import math
from typing import Optional

from region_tracking.core.geometry import Pose2D, wrap_angle

#: Reasons of :meth:`PoseHistory.lookup`.
OK = 'ok'
EMPTY = 'empty'
TOO_OLD = 'too_old'
TOO_NEW = 'too_new'


class PoseHistory:
    """Time-stamped planar poses over a sliding window, with interpolated look-up."""

    def __init__(self, duration: float, max_extrapolation: float = 0.0):
        if not (math.isfinite(duration) and duration > 0.0):
            raise ValueError(f'duration must be finite and > 0, got {duration!r}')
        if not (math.isfinite(max_extrapolation) and max_extrapolation >= 0.0):
            raise ValueError(f'max_extrapolation must be finite and >= 0, '
                             f'got {max_extrapolation!r}')
        self.duration = duration
        self.max_extrapolation = max_extrapolation
        self._times: list[float] = []
        self._poses: list[Pose2D] = []

    def __len__(self) -> int:
        """Return the number of stored poses."""
        return len(self._times)

    @property
    def latest(self) -> Optional[tuple[float, Pose2D]]:
        """Return the newest (t, pose), or None when empty."""
        if not self._times:
            return None
        return self._times[-1], self._poses[-1]

    @property
    def span(self) -> float:
        """Return the time between the oldest and the newest stored pose, s (0 when empty)."""
        return self._times[-1] - self._times[0] if self._times else 0.0

    def clear(self) -> None:
        """Forget every pose (for example after the clock jumped back)."""
        self._times.clear()
        self._poses.clear()

    def add(self, t: float, pose: Pose2D) -> bool:
        """
        Store pose at time t (any order); return False (and store nothing) if not finite.

        A pose with the same stamp as a stored one replaces it. Poses older than duration
        behind the newest are discarded.
        """
        if not (math.isfinite(t) and pose.is_finite()):
            return False
        index = bisect.bisect_left(self._times, t)
        if index < len(self._times) and self._times[index] == t:
            self._poses[index] = pose
        else:
            self._times.insert(index, t)
            self._poses.insert(index, pose)
        cutoff = self._times[-1] - self.duration
        drop = bisect.bisect_left(self._times, cutoff)
        if drop:
            del self._times[:drop]
            del self._poses[:drop]
        return True

    def lookup(self, t: float) -> tuple[Optional[Pose2D], str]:
        """Return (pose at t or None, reason): OK, EMPTY, TOO_OLD or TOO_NEW."""
        if not self._times:
            return None, EMPTY
        if not math.isfinite(t) or t < self._times[0]:
            return None, TOO_OLD
        if t >= self._times[-1]:
            if t - self._times[-1] <= self.max_extrapolation:
                return self._poses[-1], OK
            return None, TOO_NEW
        index = bisect.bisect_right(self._times, t)
        t0, t1 = self._times[index - 1], self._times[index]
        p0, p1 = self._poses[index - 1], self._poses[index]
        a = (t - t0) / (t1 - t0)
        return Pose2D(p0.x + a * (p1.x - p0.x), p0.y + a * (p1.y - p0.y),
                      wrap_angle(p0.yaw + a * wrap_angle(p1.yaw - p0.yaw))), OK

    def at(self, t: float) -> Optional[Pose2D]:
        """Return the pose at time t, or None when the history cannot answer."""
        return self.lookup(t)[0]
