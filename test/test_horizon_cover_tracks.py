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

"""Horizon Cover's tracks: velocities from consecutive reports, missed detections."""

import numpy as np

from region_tracking.core.strategy.horizon_cover import (HorizonCover, HorizonCoverConfig,
                                                         Memory)

ROBOT = np.array([[0.0, 0.0]])


def _walk(strategy, mem, times, missing=()):
    """Report a target walking east at 0.5 m/s, 3 m from the robot, except at `missing`."""
    out = None
    for t in times:
        current = (np.zeros((0, 2)) if t in missing
                   else np.array([[2.0 + 0.5 * t, 1.0]]))
        out = strategy._tracks(mem, current, ROBOT, float(t))
    return out


def test_consecutive_reports_give_the_velocity():
    xy, v, weights = _walk(HorizonCover(HorizonCoverConfig()), Memory(), range(6))
    np.testing.assert_allclose(v, [[0.5, 0.0]], atol=0.05)
    np.testing.assert_allclose(weights, [1.0])


def test_a_missed_detection_drops_the_track_unless_misses_allow_it():
    # the robot should see the target (3 m away) at t = 4 but the report misses it
    strict = HorizonCover(HorizonCoverConfig(misses=0))
    mem = Memory()
    xy, v, weights = _walk(strict, mem, range(5), missing=(4,))
    assert len(xy) == 0                                   # dropped at once
    xy, v, weights = _walk(strict, mem, [5])
    np.testing.assert_allclose(v, [[0.0, 0.0]])           # a new track: velocity unknown

    tolerant = HorizonCover(HorizonCoverConfig(misses=1))
    mem = Memory()
    xy, v, weights = _walk(tolerant, mem, range(5), missing=(4,))
    assert len(xy) == 1 and 0.0 < weights[0] < 1.0       # kept, fading like a lost track
    np.testing.assert_allclose(xy, [[4.0, 1.0]], atol=0.1)  # where it should be now
    xy, v, weights = _walk(tolerant, mem, [5])
    np.testing.assert_allclose(v, [[0.5, 0.0]], atol=0.05)  # the track goes on
    # missed twice in a row: more than misses = 1 allows
    xy, v, weights = _walk(tolerant, mem, [6, 7], missing=(6, 7))
    assert len(xy) == 0
