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
Target velocities from consecutive reports: the one track matcher the strategies share.

The team topics carry target positions only (geometry_msgs/PoseArray, no identities, no
velocities), so a strategy that predicts targets matches each report of now to the tracks it
kept (nearest prediction first, each track used once, within a gate of :data:`GATE` m plus
what a target at :data:`MAX_TARGET_SPEED` covers since the track's stamp, at most 2 s of it)
and takes the velocity from the displacement: half the new displacement rate plus half the
track's old velocity (a moving average against jitter) when the track is recent (< 5 s),
the raw rate otherwise, capped at MAX_TARGET_SPEED. Pure numpy, deterministic.
"""

from __future__ import annotations

import numpy as np

#: Largest speed a track may have (m/s); faster = a wrong association.
MAX_TARGET_SPEED = 3.0
#: Gate (m) for matching a report to a predicted track, plus MAX_TARGET_SPEED * dt.
GATE = 1.0


def match_velocities(current: np.ndarray, xy: np.ndarray, v: np.ndarray, stamp: np.ndarray,
                     now: float, velocity: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """
    Return (velocities of current (N, 2), used (K,)): each report's velocity, tracks matched.

    current (N, 2) are the targets reported now; xy (K, 2), v (K, 2) and stamp (K,) the kept
    tracks (position and velocity at their stamp). velocity False: tracks are predicted to
    stand still while matching (the velocities are estimated all the same). A report that
    matches no track gets velocity 0.
    """
    current = np.asarray(current, dtype=float).reshape(-1, 2)
    dt_all = now - stamp
    predicted = xy + (v * dt_all[:, None] if velocity else 0.0)
    used = np.zeros(len(predicted), dtype=bool)
    new_v = np.zeros_like(current)
    for i, point in enumerate(current):
        if len(predicted) == 0:
            break
        d = np.hypot(*(predicted - point).T)
        d[used] = np.inf
        j = int(np.argmin(d))
        dt = max(dt_all[j], 1e-3)
        if d[j] <= GATE + MAX_TARGET_SPEED * min(dt, 2.0):
            used[j] = True
            raw = (point - xy[j]) / dt
            speed = float(np.hypot(*raw))
            if speed > MAX_TARGET_SPEED:
                raw = raw * (MAX_TARGET_SPEED / speed)
            new_v[i] = 0.5 * raw + 0.5 * v[j] if dt < 5.0 else raw
    return new_v, used
