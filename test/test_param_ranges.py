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

"""Every parameter has a physically sensible range, upper bound included (no ROS here)."""

import importlib
import math

import numpy as np
import pytest
from region_tracking.core.ekf import GpsMeasurement, SpeedMeasurement, UnicycleEkf
from region_tracking.core.node_configs import LocalizerConfig, TrackerAdapterConfig
from region_tracking.core.params import check
from region_tracking.core.planner import PlannerConfig
from region_tracking.tools.param_reference import NODES

ALL_SPECS = [(exe, spec) for exe, module in NODES
             for spec in importlib.import_module(module).PARAMS]


def spec_of(exe, name):
    return next(s for e, s in ALL_SPECS if e == exe and s.name == name)


@pytest.mark.parametrize('exe, spec', ALL_SPECS, ids=[f'{e}.{s.name}' for e, s in ALL_SPECS])
def test_every_number_has_finite_bounds_and_its_default_passes(exe, spec):
    numeric = spec.kind in (int, float) or (spec.kind is list and spec.default and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in spec.default))
    if numeric and spec.choices is None:
        assert spec.low is not None and spec.high is not None, f'{exe}.{spec.name}: no range'
        assert math.isfinite(spec.low) and math.isfinite(spec.high)
    assert check(spec, spec.default) is None, f'{exe}.{spec.name}: default out of its range'
    assert spec.description.strip()


@pytest.mark.parametrize('name', ['accel_stddev', 'slip_stddev'])
def test_huge_localizer_noise_is_refused(name):
    """A 1e308 stddev passed validation and overflowed in the EKF's process noise."""
    assert 'must be in' in check(spec_of('localizer', name), 1.0e308)
    with pytest.raises(ValueError):
        LocalizerConfig(**{name: 1.0e308}).validate()


def test_largest_allowed_localizer_noise_keeps_the_filter_finite():
    names = ('accel_stddev', 'yaw_accel_stddev', 'slip_stddev', 'gyro_bias_walk')
    high = {n: spec_of('localizer', n).high for n in names}
    ekf = UnicycleEkf(LocalizerConfig(**high).ekf())
    ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.eye(2)))
    for k in range(1, 50):
        ekf.process(SpeedMeasurement(0.1 * k, 1.0, 0.01))
        ekf.process(GpsMeasurement(0.1 * k + 0.05, 0.1 * k, 0.0, np.eye(2)))
        ekf.process(GpsMeasurement(0.1 * k + 0.09, 1e5, 1e5, np.eye(2)))   # far outlier
    assert np.all(np.isfinite(ekf.x)) and np.all(np.isfinite(ekf.P))


@pytest.mark.parametrize('name, value', [
    ('peer_timeout', 1e308), ('merge_radius', 1e308), ('cost_scale', 1e308),
    ('regularisation', 1e-300), ('region_sigma', 1e-9), ('comm_range', 1e-9)])
def test_degenerate_planner_values_are_refused(name, value):
    """Each was accepted: a dead teammate never forgotten, all targets merged, ..."""
    assert check(spec_of('planner', name), value)
    with pytest.raises(ValueError, match=name):
        PlannerConfig(**{name: value}).validate()


def test_planner_comm_range_keeps_unlimited_and_real_ranges():
    for value in (-1.0, 8.0, 48.0):
        PlannerConfig(comm_range=value).validate()


def test_tracker_adapter_bounds_have_a_size_limit():
    """The planner's bounds had one (MAX_CELLS); the tracker_adapter's had none."""
    TrackerAdapterConfig(bounds=[0.0, 0.0, 100.0, 100.0]).validate()
    for bounds in ([0.0, 0.0, 1e6, 10.0], [0.0, 0.0, 1e308, 1e308], [5.0, 0.0, 1.0, 1.0]):
        with pytest.raises(ValueError, match='bounds'):
            if check(spec_of('tracker_adapter', 'bounds'), bounds):
                raise ValueError('bounds out of the element range')
            TrackerAdapterConfig(bounds=list(bounds)).validate()
