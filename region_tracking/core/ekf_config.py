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
The settings of the localizer's EKF (core/ekf.py): noise model, gates, limits.

Apart from the filter so that what declares the localizer's parameters
(core/node_configs.py, which every node process imports) does not import filterpy and
SciPy's statistics with it (about 1 s of CPU at each process start).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from region_tracking.core.params import param, validate as validate_params


@dataclass(frozen=True)
class EkfConfig:
    """
    Noise model and robustness settings of :class:`UnicycleEkf` (SI units).

    The tuning settings are declared with :func:`~region_tracking.core.params.param`
    (description, unit, range): they are the localizer node's parameters of the same name
    (:class:`~region_tracking.core.node_configs.LocalizerConfig` includes every one of them),
    and the filter refuses a value out of its range. The plain fields after them are the
    filter's internal limits, not node parameters.
    """

    #: Density of the white forward acceleration: the speed random-walks by
    #: accel_stddev * sqrt(dt) (continuous white-noise acceleration, see process_noise).
    accel_stddev: float = param(0.25, 'Process noise: white forward acceleration.',
                                unit='m/s^2', low=1e-4, high=100.0)
    #: Density of the white yaw acceleration. 6.0 matches a base that changes its turn rate
    #: in steps (the navigator's bang-bang turns at 10 Hz, -1.2 to +1.2 rad/s in one
    #: command; the sim applies them at once): ~0.1 % of IMU yaw gated, NIS and NEES at or
    #: below their degrees of freedom on the sim's ground truth
    #: (region_tracking.sim.ekf_consistency). The former 0.5 in a per-step model made the
    #: filter over-confident in yaw (NEES 13-16 for 3 dof) and its 99.9 % IMU gate reject
    #: 1-7 % of the yaw measurements. The IMU yaw (0.01 rad) still dominates the heading;
    #: the gate still refuses magnetic disturbances beyond ~0.15 rad.
    yaw_accel_stddev: float = param(6.0, 'Process noise: white yaw acceleration.',
                                    unit='rad/s^2', low=1e-4, high=100.0)
    slip_stddev: float = param(0.05, 'Process noise: position random walk not explained by '
                               'the unicycle.', unit='m/sqrt(s)', low=0.0, high=10.0)
    gyro_bias_walk: float = param(1e-4, 'Process noise: random walk of the gyro bias.',
                                  unit='rad/s/sqrt(s)', low=0.0, high=1.0)
    gps_antenna: tuple = param((0.0, 0.0), 'Position [x forward, y left] of the GPS antenna '
                               'on base_link.', unit='m', low=-10.0, high=10.0, length=2)
    gps_gate: float = param(13.8, 'Chi-square threshold on the squared Mahalanobis distance '
                            'of a GPS innovation (2 dof; 13.8 = 99.9 %); fixes beyond it are '
                            'rejected as outliers; 0 = no gate.', low=0.0, high=1e6)
    gps_reset_timeout: float = param(10.0, 'After this long of nothing but rejected fixes the '
                                     'filter re-centres on GPS.', unit='s', low=0.1,
                                     high=3600.0)
    imu_yaw_gate: float = param(10.8, 'Chi-square threshold (1 dof; 10.8 = 99.9 %) on an IMU '
                                'yaw innovation (magnetic disturbances); 0 = no gate. The gyro '
                                'is never gated.', low=0.0, high=1e6)
    imu_reset_timeout: float = param(5.0, 'After this long of nothing but rejected IMU yaw the '
                                     'heading is set to it.', unit='s', low=0.1, high=3600.0)
    initial_yaw: float = param(0.0, 'Heading at the first fix when no IMU orientation has '
                               'been seen.', unit='rad', low=-math.pi, high=math.pi)
    initial_yaw_stddev: float = param(math.pi, 'Stddev of initial_yaw.', unit='rad', low=0.0,
                                      high=10.0, low_open=True)
    max_lag: float = param(1.0, 'Out-of-order window: a measurement up to this much older '
                           'than the newest is inserted in order (later ones replayed); older '
                           'ones are dropped.', unit='s', low=0.0, high=30.0)
    #: Predictions are never taken further than max_gap: dead reckoning over such a gap
    #: would be a guess.
    max_gap: float = param(10.0, 'A measurement this long after the previous one restarts '
                           'the filter.', unit='s', low=0.01, high=3600.0)
    # -- internal limits (not parameters) --------------------------------------------------
    #: Initial stddev of the gyro bias (rad/s), speed (m/s) and yaw rate (rad/s).
    initial_gyro_bias_stddev: float = 0.01
    initial_speed_stddev: float = 1.0
    initial_yaw_rate_stddev: float = 0.5
    #: Longest single prediction step (s); longer intervals are integrated in sub-steps.
    max_step: float = 0.1
    #: Floor of every measurement variance, so no sensor is believed absolutely.
    min_variance: float = 1e-6
    #: Measurements beyond these are out of range (refused): |speed| (m/s), |gyro| (rad/s),
    #: |east|, |north| from the datum (m), any variance.
    max_speed: float = 20.0
    max_yaw_rate: float = 10.0
    max_position: float = 1e6
    max_variance: float = 1e8

    def __post_init__(self):
        """Refuse settings that would make the filter meaningless (ValueError naming it)."""
        if isinstance(self.gps_antenna, (list, tuple)):
            object.__setattr__(self, 'gps_antenna', tuple(self.gps_antenna))
        validate_params(self)      # every parameter's own range (its param(...))
        object.__setattr__(self, 'gps_antenna', tuple(float(v) for v in self.gps_antenna))
        for name in ('initial_yaw_stddev', 'initial_speed_stddev', 'initial_yaw_rate_stddev',
                     'initial_gyro_bias_stddev', 'max_step', 'min_variance', 'max_speed',
                     'max_yaw_rate', 'max_position', 'max_variance'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f'{name} must be finite and > 0, got {value!r}')
