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
The localizer's EKF is consistent with the simulated robot: NIS, NEES, gate rates.

One robot drives in the sim (its GPS, IMU and odometry as the sim_world node makes them)
with the navigator's steering law; region_tracking.sim.ekf_consistency feeds the readings to
the core EKF and compares with the ground truth. The filter's defaults were tuned on seeds
0-1; this checks seed 5. With the former process model (0.5 rad/s^2 yaw acceleration in a
per-step Q) the 99.9 % IMU yaw gate rejected 1.4 % here and the (x, y, yaw) NEES was 16
(and over DDS, with the real navigator's sharper turns, 7 %: 243 of 3216 in 90 s).
"""

import numpy as np
import pytest
from region_tracking.core import params
from region_tracking.core.ekf import (EkfConfig, GpsMeasurement, ImuMeasurement, process_noise,
                                      sensor_of, UnicycleEkf)
from region_tracking.sim.ekf_consistency import run


def test_gates_reject_about_their_tail_and_nis_nees_match_their_dof():
    summary = run(duration=300.0, seed=5).summary()
    print({k: round(v, 4) for k, v in summary.items()})
    # 99.9 % gates: about 0.1 % rejected (the sim's turn-rate steps make a short tail)
    assert summary['reject_imu'] < 0.004, summary
    assert summary['reject_gps'] < 0.004, summary
    assert summary['count_imu'] > 5000 and summary['count_gps'] > 1000
    # NIS mean at its degrees of freedom for GPS (2); IMU yaw (1 dof) below it: the turn
    # rate changes in rare large steps, so a Gaussian model that covers the steps' tail is
    # cautious on the many steps without a change
    assert 1.6 < summary['nis_gps'] < 2.4, summary
    assert 0.1 < summary['nis_imu_yaw'] < 1.3, summary
    # NEES of (x, y, yaw), 3 dof: not over-confident (the slip term keeps it cautious)
    assert 1.0 < summary['nees'] < 4.0, summary


def test_rejections_are_counted_per_sensor():
    ekf = UnicycleEkf(EkfConfig())
    cov = [[0.25, 0.0], [0.0, 0.25]]
    ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.array(cov)))
    ekf.process(ImuMeasurement(0.1, 0.0, 1e-4, None, 1.0))
    ekf.process(ImuMeasurement(0.2, 1.5, 1e-4, None, 1.0))     # 150 sigma: gated
    ekf.process(GpsMeasurement(0.3, 0.1, 0.0, np.array(cov)))
    assert ekf.rejected('imu') == 1 and ekf.rejected('gps') == 0
    assert sum(ekf.sensor_counts['gps'].values()) == 2
    assert sensor_of(ImuMeasurement(0.0, 0.0, 1.0, None, 1.0)) == 'imu'


def test_huge_noise_is_refused_and_the_largest_allowed_never_overflows():
    for name in ('accel_stddev', 'yaw_accel_stddev', 'slip_stddev', 'gyro_bias_walk'):
        with pytest.raises(ValueError):
            EkfConfig(**{name: 1e308})
    highs = {s.name: s.high for s in params.specs(EkfConfig)}
    config = EkfConfig(**{name: highs[name] for name in ('accel_stddev', 'yaw_accel_stddev',
                                                         'slip_stddev', 'gyro_bias_walk')})
    q = process_noise(np.zeros(6), 10.0, config)
    assert np.isfinite(q).all()
