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
The paper's performance measure, the Observation of Eq. 1.

    Observation = sum_{t=0}^{T} n(t) / N * 1 / T * 100

n(t) is the number of targets within sensing range of at least one robot at time t (a target
seen by two robots counts once) and N the number of targets. Time is sampled by the caller's
steps; each sample is weighted by its duration, so uneven steps and a target count that
changes at run time (targets added or removed) are handled: the fraction n(t)/N(t) is
averaged over time.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def observed_mask(robots_xy: np.ndarray, targets_xy: np.ndarray,
                  sensing_range: float) -> np.ndarray:
    """
    Return a bool (N,) array: True for each target within sensing_range of >= 1 robot.

    robots_xy is (M, 2), targets_xy (N, 2); distances are Euclidean (an omnidirectional
    sensor); a target exactly at the range boundary counts as seen.
    """
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    targets = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    if len(robots) == 0 or len(targets) == 0:
        return np.zeros(len(targets), dtype=bool)
    diff = targets[:, None, :] - robots[None, :, :]
    dist2 = np.einsum('nmk,nmk->nm', diff, diff)
    return np.any(dist2 <= sensing_range * sensing_range, axis=1)


def observed_count(robots_xy: np.ndarray, targets_xy: np.ndarray, sensing_range: float) -> int:
    """Return n(t): how many targets are within sensing_range of at least one robot."""
    return int(np.count_nonzero(observed_mask(robots_xy, targets_xy, sensing_range)))


class ObservationMeter:
    """
    A running Observation (Eq. 1, percent) accumulated over time steps.

    Call :meth:`update` once per step with the robots' and targets' true positions and the
    step's duration; :attr:`value` is the Observation so far (0 before any time elapsed).
    Steps with no targets at all do not count towards T (n/N is undefined there).
    """

    def __init__(self, sensing_range: float) -> None:
        """Start an empty meter for a sensor of the given range (m, > 0)."""
        if not (sensing_range > 0.0 and np.isfinite(sensing_range)):
            raise ValueError(f'sensing_range must be finite and > 0, got {sensing_range!r}')
        self.sensing_range = float(sensing_range)
        self._weighted = 0.0
        self._time = 0.0
        self.last_count = 0
        self.last_total = 0

    def update(self, robots_xy: np.ndarray, targets_xy: np.ndarray, dt: float) -> int:
        """Add one step of duration dt (s, >= 0); return n(t) of this step."""
        if not (dt >= 0.0 and np.isfinite(dt)):
            raise ValueError(f'dt must be finite and >= 0, got {dt!r}')
        targets = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
        n = observed_count(robots_xy, targets, self.sensing_range)
        self.last_count, self.last_total = n, len(targets)
        if len(targets):
            self._weighted += dt * n / len(targets)
            self._time += dt
        return n

    def add_fraction(self, fraction: float, dt: float) -> None:
        """Add one step whose n(t)/N is already known (the batch runner's fast path)."""
        self._weighted += dt * float(fraction)
        self._time += dt

    @property
    def elapsed(self) -> float:
        """Return the time T (s) the Observation is averaged over."""
        return self._time

    @property
    def value(self) -> float:
        """Return the Observation so far, in percent (0..100)."""
        return 100.0 * self._weighted / self._time if self._time > 0.0 else 0.0


def observation(fractions: ArrayLike, durations: ArrayLike | float | None = None) -> float:
    """Return Eq. 1 (percent) from per-step n(t)/N fractions and optional step durations."""
    frac = np.asarray(fractions, dtype=float).reshape(-1)
    if len(frac) == 0:
        return 0.0
    if durations is None:
        return float(100.0 * frac.mean())
    w = np.broadcast_to(np.asarray(durations, dtype=float), frac.shape)
    total = float(w.sum())
    return float(100.0 * (frac * w).sum() / total) if total > 0.0 else 0.0
