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
Constant-velocity Kalman filters for many 2-D target tracks at once.

The model of every track: position and velocity per axis, white-noise acceleration of
spectral density ``accel_noise`` (m^2/s^3), position measurements with a standard deviation
of ``position_noise`` (m) per axis. Both axes share the model and are measured together, so
one 2 x 2 covariance (position-position, position-velocity, velocity-velocity) serves both:
the filters of N tracks are N of those, updated in a few array operations (a track per
filterpy.kalman.KalmanFilter gives the same numbers, see test/test_track_filter.py, at a
cost the planner's 1 Hz loop over every robot's tracks does not need to pay).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TrackNoise:
    """Noise of the constant-velocity model."""

    position_noise: float = 0.1      # m, per axis, of a reported position
    accel_noise: float = 0.05        # m^2/s^3, white-noise acceleration density per axis
    initial_speed_sd: float = 1.0    # m/s, per axis, of a new track's unknown velocity


def new_covariance(count: int, noise: TrackNoise) -> np.ndarray:
    """Return (count, 3) covariances [pp, pv, vv] of tracks started from one report."""
    cov = np.zeros((count, 3))
    cov[:, 0] = noise.position_noise ** 2
    cov[:, 2] = noise.initial_speed_sd ** 2
    return cov


def predict(xy: np.ndarray, v: np.ndarray, cov: np.ndarray, dt: np.ndarray,
            noise: TrackNoise) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the tracks' positions and covariances dt (N,) seconds later.

    xy, v (N, 2); cov (N, 3) as [pp, pv, vv]. The velocity does not change in a prediction.
    """
    dt = np.asarray(dt, dtype=float)
    q = noise.accel_noise
    pp, pv, vv = cov[:, 0], cov[:, 1], cov[:, 2]
    out = np.empty_like(cov)
    out[:, 0] = pp + 2.0 * dt * pv + dt * dt * vv + q * dt ** 3 / 3.0
    out[:, 1] = pv + dt * vv + q * dt * dt / 2.0
    out[:, 2] = vv + q * dt
    return xy + v * dt[:, None], out


def update(xy: np.ndarray, v: np.ndarray, cov: np.ndarray, measured: np.ndarray,
           noise: TrackNoise) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Return (xy, v, cov) of predicted tracks after one position measurement each.

    xy, v, measured (N, 2); cov (N, 3) as [pp, pv, vv] (already predicted to the
    measurement's time).
    """
    pp, pv, vv = cov[:, 0], cov[:, 1], cov[:, 2]
    innovation_var = pp + noise.position_noise ** 2
    gain_p, gain_v = pp / innovation_var, pv / innovation_var
    residual = measured - xy
    out = np.empty_like(cov)
    out[:, 0] = (1.0 - gain_p) * pp
    out[:, 1] = (1.0 - gain_p) * pv
    out[:, 2] = vv - gain_v * pv
    return xy + gain_p[:, None] * residual, v + gain_v[:, None] * residual, out
