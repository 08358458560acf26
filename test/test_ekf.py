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

"""The core EKF (region_tracking.core.ekf) on synthetic trajectories, and its conversions."""

import math
import random

from hypothesis import given, settings, strategies as st
import numpy as np
from processes.probe_localizer_scenario import measurements, SensorModel, truth
import pytest

from region_tracking.core import ekf as core
from region_tracking.core.ekf import (EkfConfig, GpsMeasurement, ImuMeasurement,
                                      SpeedMeasurement, UnicycleEkf)
from region_tracking.core.geometry import quaternion_from_yaw, wrap_angle


def run(items, config=EkfConfig(), start=10.0):
    """Feed items; return (filter, EKF errors at GPS times, raw GPS errors, outcomes)."""
    ekf = UnicycleEkf(config)
    err_ekf, err_gps, outcomes = [], [], []
    for m in items:
        outcome = ekf.process(m)
        if isinstance(m, GpsMeasurement):
            outcomes.append((m.t, outcome))
            if m.t >= start:
                x, y = truth(m.t)[:2]
                err_ekf.append(math.hypot(ekf.x[0] - x, ekf.x[1] - y))
                err_gps.append(math.hypot(m.east - x, m.north - y))
    return ekf, np.array(err_ekf), np.array(err_gps), outcomes


def rmse(errors):
    return float(np.sqrt(np.mean(np.square(errors))))


@pytest.mark.parametrize('model, goal', [
    (SensorModel(), 0.25),
    (SensorModel(imu_orientation=False), 0.25),
    (SensorModel(imu_orientation=False, odom=False), 0.4),
])
def test_rmse_clearly_below_raw_gps(model, goal):
    items, _ = measurements(240.0, model, seed=3)
    ekf, err_ekf, err_gps, _ = run(items)
    ratio = rmse(err_ekf) / rmse(err_gps)
    print(f'RMSE EKF {rmse(err_ekf):.3f} m, raw GPS {rmse(err_gps):.3f} m, ratio {ratio:.3f}')
    assert 1.2 < rmse(err_gps) < 1.7     # 1 m per axis: sqrt(2) in the plane
    assert ratio < goal
    x, y, yaw, v, w = truth(240.0)
    state = ekf.x
    assert abs(wrap_angle(state[2] - yaw)) < 0.1
    assert abs(state[3] - v) < 0.1


@pytest.mark.parametrize('offset', [1.5, -2.5, 3.0])
def test_yaw_converges_from_wrong_guess_without_imu_orientation(offset):
    # gyro only: the heading must come from GPS motion (and odometry's speed sign)
    items, _ = measurements(60.0, SensorModel(imu_orientation=False), seed=5)
    ekf = UnicycleEkf(EkfConfig(initial_yaw=wrap_angle(truth(0.0)[2] + offset)))
    errors = []
    for m in items:
        ekf.process(m)
        errors.append((m.t, abs(wrap_angle(ekf.x[2] - truth(m.t)[2]))))
    assert errors[0][1] > 1.0
    late = [e for t, e in errors if t >= 30.0]
    # (the process noise admits the navigator's stepped turn rates: a gyro-only heading
    # is held by GPS motion alone and wanders a little more than with a smooth-motion model)
    assert max(late) < 0.2
    assert ekf.P[2, 2] < 0.1 ** 2


def test_yaw_from_imu_orientation_at_once():
    items, _ = measurements(5.0, SensorModel(), seed=6)
    ekf = UnicycleEkf(EkfConfig(initial_yaw=wrap_angle(truth(0.0)[2] + 3.0)))
    for m in items:
        ekf.process(m)
    assert abs(wrap_angle(ekf.x[2] - truth(5.0)[2])) < 0.05


def test_imu_yaw_before_first_fix_is_the_initial_heading():
    ekf = UnicycleEkf()
    assert ekf.process(ImuMeasurement(0.0, 1.2, 0.01, 0.0, 1e-4)) == core.WAITING
    assert ekf.process(GpsMeasurement(0.1, 3.0, 4.0, np.eye(2))) == core.INITIALIZED
    assert ekf.x[:3] == pytest.approx([3.0, 4.0, 1.2])
    assert ekf.P[2, 2] == pytest.approx(0.01)


def test_twenty_metre_jump_rejected():
    model = SensorModel(jumps=[(60.0, 65.0, 20.0, 0.0)])
    items, _ = measurements(120.0, model, seed=7)
    ekf = UnicycleEkf()
    worst = 0.0
    outcomes = {}
    for m in items:
        outcome = ekf.process(m)
        if isinstance(m, GpsMeasurement) and 60.0 <= m.t < 65.0:
            outcomes[outcome] = outcomes.get(outcome, 0) + 1
        if 55.0 <= m.t <= 75.0:
            x, y = truth(m.t)[:2]
            worst = max(worst, math.hypot(ekf.x[0] - x, ekf.x[1] - y))
    assert outcomes == {core.REJECTED: 25}
    assert worst < 0.6


def test_persistent_disagreement_recentres_on_gps():
    # not multipath: the robot really is elsewhere (kidnapped); after the reset timeout the
    # filter follows GPS again
    model = SensorModel(jumps=[(30.0, 120.0, 25.0, 0.0)])
    items, _ = measurements(60.0, model, seed=8)
    ekf = UnicycleEkf(EkfConfig(gps_reset_timeout=5.0))
    outcomes = [ekf.process(m) for m in items]
    assert core.RESET in outcomes
    x, y = truth(60.0)[:2]
    assert math.hypot(ekf.x[0] - x - 25.0, ekf.x[1] - y) < 1.0


@pytest.mark.parametrize('odom', [True, False])
def test_thirty_second_outage_bounded_while_covariance_grows(odom):
    model = SensorModel(outages=[(60.0, 90.0)], odom=odom)
    items, _ = measurements(120.0, model, seed=9)
    ekf = UnicycleEkf()
    sigma, worst = {}, 0.0
    for m in items:
        ekf.process(m)
        x, y = truth(m.t)[:2]
        error = math.hypot(ekf.x[0] - x, ekf.x[1] - y)
        if 60.0 <= m.t < 90.0:
            worst = max(worst, error)
            sigma.setdefault('start', math.sqrt(ekf.P[0, 0] + ekf.P[1, 1]))
            sigma['end'] = math.sqrt(ekf.P[0, 0] + ekf.P[1, 1])
        if m.t >= 110.0:
            # back on GPS (without odometry the speed comes from GPS alone: noisier)
            assert error < (1.0 if odom else 1.5)
    print(f'outage (odom={odom}): worst error {worst:.2f} m, sigma {sigma}')
    assert sigma['end'] > 1.5 * sigma['start']
    assert worst < (1.0 if odom else 8.0)
    assert worst < 3.0 * sigma['end']   # the covariance honestly covers the error


def test_late_measurements_are_replayed_in_order():
    items, _ = measurements(40.0, SensorModel(), seed=11)
    in_order = UnicycleEkf()
    for m in items:
        in_order.process(m)
    # deliver every GPS fix 0.3 s late (as a slow receiver would), IMU and odom on time;
    # the first fix on time, so both filters start from the same fix (a late first fix
    # drops the measurements before it, and that start difference decays only slowly)
    first = min(m.t for m in items if isinstance(m, GpsMeasurement))
    delayed = sorted(items, key=lambda m: m.t + (
        0.3 if isinstance(m, GpsMeasurement) and m.t > first else 0))
    late = UnicycleEkf()
    for m in delayed:
        late.process(m)
    assert late.t == in_order.t
    assert np.allclose(late.x, in_order.x, atol=1e-6)
    assert np.allclose(late.P, in_order.P, atol=1e-9)
    assert late.counts.get(core.TOO_OLD, 0) == 0


def test_shuffled_within_window_never_crashes_or_goes_non_finite():
    items, _ = measurements(30.0, SensorModel(), seed=12)
    rng = random.Random(4)
    jittered = sorted(items, key=lambda m: m.t + rng.uniform(0.0, 0.5))
    ekf = UnicycleEkf()
    for m in jittered:
        ekf.process(m)
        assert np.all(np.isfinite(ekf.x)) and np.all(np.isfinite(ekf.P))
    x, y = truth(30.0)[:2]
    assert math.hypot(ekf.x[0] - x, ekf.x[1] - y) < 0.6


def test_too_old_refused():
    ekf = UnicycleEkf(EkfConfig(max_lag=1.0))
    ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.eye(2)))
    for k in range(1, 40):
        ekf.process(SpeedMeasurement(0.1 * k, 0.0, 0.01))
    before = ekf.x
    assert ekf.process(GpsMeasurement(1.0, 5.0, 5.0, np.eye(2))) == core.TOO_OLD
    assert ekf.process(GpsMeasurement(3.5, 0.2, 0.1, np.eye(2))) == core.ACCEPTED
    assert ekf.x[0] != before[0]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(['gps', 'imu', 'odom']),
                          st.floats(-5.0, 20.0) | st.sampled_from([math.nan, math.inf]),
                          st.floats(allow_nan=True, allow_infinity=True),
                          st.floats(allow_nan=True, allow_infinity=True),
                          st.floats(-1.0, 1e6) | st.sampled_from([math.nan, math.inf])),
                min_size=1, max_size=40))
def test_nan_never_enters_the_state(events):
    ekf = UnicycleEkf()
    ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.eye(2)))
    for kind, t, a, b, var in events:
        if kind == 'gps':
            m = GpsMeasurement(t, a, b, np.diag([var, var]))
        elif kind == 'imu':
            m = ImuMeasurement(t, a, var, b, var)
        else:
            m = SpeedMeasurement(t, a, var)
        ekf.process(m)
        assert np.all(np.isfinite(ekf.x)) and np.all(np.isfinite(ekf.P))
        assert -math.pi <= ekf.x[2] < math.pi
    if ekf.initialized:
        x, P = ekf.predicted(ekf.t + 1.0)
        assert np.all(np.isfinite(x)) and np.all(np.isfinite(P))


def test_invalid_measurements_refused():
    ekf = UnicycleEkf()
    assert ekf.process(GpsMeasurement(0.0, math.nan, 0.0, np.eye(2))) == core.INVALID
    assert not ekf.initialized
    assert ekf.process(GpsMeasurement(0.0, 1.0, 0.0, np.zeros((2, 2)))) == core.INVALID
    assert ekf.process(GpsMeasurement(0.0, 1.0, 0.0, np.eye(2))) == core.INITIALIZED
    assert ekf.process(ImuMeasurement(0.1, None, 1.0, None, 1.0)) == core.INVALID
    assert ekf.process(ImuMeasurement(0.1, 0.5, -1.0, None, 1.0)) == core.INVALID
    assert ekf.process(SpeedMeasurement(0.1, math.inf, 1.0)) == core.INVALID
    assert ekf.process(SpeedMeasurement(math.nan, 1.0, 1.0)) == core.INVALID
    assert ekf.counts[core.INVALID] == 6


def test_predicted_does_not_change_the_filter():
    ekf = UnicycleEkf()
    ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.eye(2)))
    ekf.process(ImuMeasurement(0.0, math.pi / 2, 1e-4, 0.0, 1e-4))
    ekf.process(SpeedMeasurement(0.0, 1.0, 1e-4))
    x0, p0 = ekf.x, ekf.P
    x, P = ekf.predicted(2.0)
    assert x[:2] == pytest.approx([0.0, 2.0], abs=0.05)
    assert P[0, 0] > p0[0, 0]
    assert np.array_equal(ekf.x, x0) and np.array_equal(ekf.P, p0)
    with pytest.raises(RuntimeError):
        UnicycleEkf().predicted(1.0)


def test_unicycle_jacobian_matches_finite_differences():
    x = np.array([1.0, 2.0, 0.7, 1.3, -0.4, 0.01])
    _, jac = core.unicycle_step(x, 0.1)
    eps = 1e-6
    for j in range(6):
        d = np.zeros(6)
        d[j] = eps
        numeric = (core.unicycle_step(x + d, 0.1)[0] - core.unicycle_step(x - d, 0.1)[0]) / (
            2 * eps)
        assert jac[:, j] == pytest.approx(numeric, abs=1e-6)


# ------------------------------------------------------------------ message conventions
def test_gps_covariance_types():
    cov = [4.0, 1.0, 0.0, 1.0, 9.0, 0.0, 0.0, 0.0, 16.0]
    unknown = core.gps_covariance(core.COVARIANCE_TYPE_UNKNOWN, cov, 2.0)
    assert unknown == pytest.approx(np.eye(2) * 4.0)
    diag = core.gps_covariance(core.COVARIANCE_TYPE_DIAGONAL_KNOWN, cov, 2.0, 0.0)
    assert diag == pytest.approx(np.diag([4.0, 9.0]))
    approx = core.gps_covariance(core.COVARIANCE_TYPE_APPROXIMATED, cov, 2.0, 0.0)
    assert approx == pytest.approx(np.diag([4.0, 9.0]))
    full = core.gps_covariance(core.COVARIANCE_TYPE_KNOWN, cov, 2.0, 0.0)
    assert full == pytest.approx(np.array([[4.0, 1.0], [1.0, 9.0]]))
    bad = [math.nan] + cov[1:]
    assert core.gps_covariance(core.COVARIANCE_TYPE_KNOWN, bad, 2.0, 0.0) == pytest.approx(
        np.eye(2) * 4.0)
    zeros = [0.0] * 9
    assert core.gps_covariance(core.COVARIANCE_TYPE_DIAGONAL_KNOWN, zeros, 3.0, 0.0) == \
        pytest.approx(np.eye(2) * 9.0)


def test_imu_covariance_conventions():
    assert core.imu_variance([-1.0] + [0.0] * 8, 0.1) is None
    assert core.imu_variance([0.0] * 9, 0.1) == pytest.approx(0.01)
    assert core.imu_variance([1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 4e-4], 0.1) == pytest.approx(4e-4)
    assert core.imu_variance([math.nan] * 9, 0.1) == pytest.approx(0.01)
    assert core.imu_variance(np.array([0.0] * 8 + [4e-4]), 0.1) == pytest.approx(4e-4)


def test_imu_yaw_offset_and_declination():
    q = quaternion_from_yaw(0.3)
    assert core.imu_yaw(q) == pytest.approx(0.3)
    assert core.imu_yaw(q, yaw_offset=math.pi / 2) == pytest.approx(0.3 + math.pi / 2)
    # declination 10 deg east: magnetic east is 10 deg clockwise of true east
    assert core.imu_yaw(q, magnetic_declination=math.radians(10)) == pytest.approx(
        0.3 - math.radians(10))
    assert core.imu_yaw((0.0, 0.0, 0.0, 0.0)) is None
    assert core.imu_yaw((0.0, 0.0, math.nan, 1.0)) is None
    assert core.imu_yaw((0.0, 0.0, 0.0, 5.0)) is None


def test_config_refuses_nonsense():
    with pytest.raises(ValueError):
        EkfConfig(accel_stddev=-1.0)
    with pytest.raises(ValueError):
        EkfConfig(max_step=0.0)
    with pytest.raises(ValueError):
        EkfConfig(gps_reset_timeout=math.nan)


def test_out_of_range_refused():
    ekf = UnicycleEkf()
    assert ekf.process(GpsMeasurement(0.0, 2e6, 0.0, np.eye(2))) == core.INVALID
    assert ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.eye(2) * 1e9)) == core.INVALID
    assert ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.eye(2))) == core.INITIALIZED
    assert ekf.process(SpeedMeasurement(0.1, 6e153, 1.0)) == core.INVALID
    assert ekf.process(ImuMeasurement(0.1, None, 1.0, 50.0, 1.0)) == core.INVALID
    assert np.all(np.isfinite(ekf.predicted(5.0)[1]))


def test_long_gap_restarts_instead_of_guessing():
    ekf = UnicycleEkf(EkfConfig(max_gap=10.0))
    ekf.process(GpsMeasurement(0.0, 0.0, 0.0, np.eye(2)))
    ekf.process(SpeedMeasurement(0.0, 1.0, 1e-4))
    x, _ = ekf.predicted(1e9)     # a prediction never runs away (nor takes forever)
    assert abs(x[0]) < 11.0 and abs(x[1]) < 11.0
    assert ekf.process(SpeedMeasurement(100.0, 1.0, 1e-4)) == core.RESTARTED
    assert not ekf.initialized
    assert ekf.process(GpsMeasurement(100.5, 7.0, 8.0, np.eye(2))) == core.INITIALIZED
    assert ekf.x[:2] == pytest.approx([7.0, 8.0])


def test_started_at_marks_the_first_fix():
    ekf = UnicycleEkf()
    assert ekf.started_at is None
    ekf.process(GpsMeasurement(5.0, 0.0, 0.0, np.eye(2)))
    assert ekf.started_at == 5.0
    assert ekf.process(ImuMeasurement(4.0, 0.0, 0.01, None, 1.0)) == core.TOO_OLD
    ekf.reset()
    assert ekf.started_at is None


def test_gps_antenna_offset_is_modelled():
    # antenna 0.8 m ahead of base_link: ignoring it costs accuracy; modelling it does not
    model = SensorModel(antenna=(0.8, 0.2))
    items, _ = measurements(120.0, model, seed=13)
    _, naive, gps, _ = run(items)
    ekf, aware, _, _ = run(items, EkfConfig(gps_antenna=(0.8, 0.2)))
    assert rmse(aware) < 0.25
    assert rmse(naive) > 2.0 * rmse(aware)
    x, y = truth(120.0)[:2]
    assert math.hypot(ekf.x[0] - x, ekf.x[1] - y) < 0.5


def test_gps_model_jacobian_matches_finite_differences():
    x = np.array([1.0, 2.0, 0.7, 1.3, -0.4, 0.01])
    _, jac = core.gps_model(x, (0.8, -0.3))
    eps = 1e-6
    for j in range(6):
        d = np.zeros(6)
        d[j] = eps
        numeric = (core.gps_model(x + d, (0.8, -0.3))[0]
                   - core.gps_model(x - d, (0.8, -0.3))[0]).reshape(-1) / (2 * eps)
        assert jac[:, j] == pytest.approx(numeric, abs=1e-6)
    with pytest.raises(ValueError):
        EkfConfig(gps_antenna=(50.0, 0.0))


def test_imu_yaw_disturbance_rejected():
    # a 1 rad magnetic disturbance for 3 s: the gyro carries the heading through it
    items, _ = measurements(60.0, SensorModel(yaw_jumps=[(30.0, 33.0, 1.0)]), seed=14)
    ekf = UnicycleEkf()
    worst, outcomes = 0.0, {}
    for m in items:
        outcome = ekf.process(m)
        if isinstance(m, ImuMeasurement) and 30.0 <= m.t < 33.0:
            outcomes[outcome] = outcomes.get(outcome, 0) + 1
        if 25.0 <= m.t <= 40.0:
            worst = max(worst, abs(wrap_angle(ekf.x[2] - truth(m.t)[2])))
    assert outcomes == {core.REJECTED: 150}
    assert worst < 0.07


def test_persistent_imu_yaw_offset_is_taken_after_the_timeout():
    items, _ = measurements(60.0, SensorModel(yaw_jumps=[(30.0, 100.0, 1.0)]), seed=15)
    ekf = UnicycleEkf(EkfConfig(imu_reset_timeout=5.0))
    outcomes = [(m.t, ekf.process(m)) for m in items]
    resets = [t for t, outcome in outcomes if outcome == core.RESET]
    assert resets and 35.0 <= resets[0] < 36.0
    assert abs(wrap_angle(ekf.x[2] - truth(60.0)[2] - 1.0)) < 0.1
