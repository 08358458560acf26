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

"""The many-track constant-velocity filter equals one filterpy KalmanFilter per track."""

from filterpy.kalman import KalmanFilter
import numpy as np

from region_tracking.core import track_filter
from region_tracking.core.strategy.horizon_cover import (HorizonCover, HorizonCoverConfig,
                                                         Memory)


def _filterpy_track(z0, noise):
    kf = KalmanFilter(dim_x=4, dim_z=2)
    kf.x = np.array([z0[0], 0.0, z0[1], 0.0])
    kf.P = np.diag([noise.position_noise ** 2, noise.initial_speed_sd ** 2] * 2)
    kf.H = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    kf.R = np.eye(2) * noise.position_noise ** 2
    return kf


def _filterpy_step(kf, dt, z, noise):
    kf.F = np.kron(np.eye(2), np.array([[1.0, dt], [0.0, 1.0]]))
    # the continuous white-noise acceleration model: Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]]
    block = noise.accel_noise * np.array([[dt ** 3 / 3.0, dt ** 2 / 2.0],
                                          [dt ** 2 / 2.0, dt]])
    kf.Q = np.kron(np.eye(2), block)
    kf.predict()
    kf.update(np.asarray(z))


def test_tracks_equal_filterpy_filters():
    rng = np.random.default_rng(7)
    noise = track_filter.TrackNoise(position_noise=0.3, accel_noise=0.2)
    n = 5
    truth = rng.uniform(0, 50, (n, 2))
    speed = rng.uniform(-1, 1, (n, 2))
    xy = truth + rng.normal(0, 0.3, (n, 2))
    v = np.zeros((n, 2))
    cov = track_filter.new_covariance(n, noise)
    filters = [_filterpy_track(z, noise) for z in xy]
    for _ in range(12):
        dt = rng.uniform(0.2, 3.0, n)
        truth = truth + speed * dt[:, None]
        z = truth + rng.normal(0, 0.3, (n, 2))
        xy_p, cov_p = track_filter.predict(xy, v, cov, dt, noise)
        xy, v, cov = track_filter.update(xy_p, v, cov_p, z, noise)
        for k, kf in enumerate(filters):
            _filterpy_step(kf, dt[k], z[k], noise)
    for k, kf in enumerate(filters):
        np.testing.assert_allclose(xy[k], kf.x[[0, 2]], atol=1e-9)
        np.testing.assert_allclose(v[k], kf.x[[1, 3]], atol=1e-9)
        np.testing.assert_allclose(cov[k], [kf.P[0, 0], kf.P[0, 1], kf.P[1, 1]], atol=1e-9)
        np.testing.assert_allclose(kf.P[0:2, 2:4], 0.0, atol=1e-12)   # axes independent


def test_noisy_reports_give_a_steady_velocity():
    """0.3 m noise at 1 Hz: the filter's velocity error is far below a frame difference."""
    rng = np.random.default_rng(3)
    noise = track_filter.TrackNoise(position_noise=0.3, accel_noise=0.05)
    n = 400
    truth = np.zeros((n, 2))
    velocity = np.tile([0.5, 0.0], (n, 1))
    xy = truth + rng.normal(0, 0.3, (n, 2))
    v = np.zeros((n, 2))
    cov = track_filter.new_covariance(n, noise)
    dt = np.ones(n)
    for _ in range(15):
        truth = truth + velocity
        z = truth + rng.normal(0, 0.3, (n, 2))
        xy_p, cov_p = track_filter.predict(xy, v, cov, dt, noise)
        xy, v, cov = track_filter.update(xy_p, v, cov_p, z, noise)
    error = np.sqrt(np.mean(np.sum((v - velocity) ** 2, axis=1)))
    frame_difference_error = np.hypot(0.3 * np.sqrt(2), 0.3 * np.sqrt(2))
    assert error < frame_difference_error / 3.0
    # and the filter is not overconfident (it allows for turns the straight walk lacks)
    assert error ** 2 < 1.5 * 2 * cov[:, 2].mean()


def test_horizon_cover_tracks_a_moving_target():
    """Horizon Cover's tracks: a target reported each second gets its velocity."""
    strategy = HorizonCover(HorizonCoverConfig())
    mem = Memory()
    robots = np.array([[0.0, 0.0]])
    for t in range(6):
        current = np.array([[2.0 + 0.5 * t, 1.0], [-3.0, 2.0 - 0.4 * t]])
        xy, v, weights = strategy._tracks(mem, current, robots, float(t))
    np.testing.assert_allclose(v, [[0.5, 0.0], [0.0, -0.4]], atol=0.05)
    np.testing.assert_allclose(xy, current, atol=0.05)
    assert (weights == 1.0).all()
