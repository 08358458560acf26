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
The localizer's EKF (core/ekf.py): speed of predict+update, and accuracy.

Accuracy is measured on the synthetic figure eight of
test/processes/probe_localizer_scenario.py (1 m GPS at 5 Hz, IMU at 50 Hz, odometry 20 Hz).

Speed: measurements fused per second (each one a prediction to its stamp plus an update),
per kind and for the mixed stream a robot produces; the cost of a late GPS fix (rewind and
replay). Accuracy: position RMSE against raw GPS, yaw convergence from a wrong guess, a 20 m
multipath jump, a 30 s GPS outage.
"""

import math
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'test', 'processes'))
sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402
from probe_localizer_scenario import measurements, SensorModel, truth  # noqa: E402
from region_tracking.core import ekf as core  # noqa: E402
from region_tracking.core.ekf import (EkfConfig, GpsMeasurement, ImuMeasurement,  # noqa: E402
                                      SpeedMeasurement, UnicycleEkf)
from region_tracking.core.geometry import wrap_angle  # noqa: E402


def _rate(items, repeat_seconds=2.0):
    """Fuse items (in order) into fresh filters for about repeat_seconds; return items/s."""
    done, elapsed = 0, 0.0
    while elapsed < repeat_seconds:
        ekf = UnicycleEkf()
        start = time.perf_counter()
        for m in items:
            ekf.process(m)
        elapsed += time.perf_counter() - start
        done += len(items)
    return done / elapsed


def _speed_rows():
    rows = []
    mixed, _ = measurements(60.0, SensorModel(), seed=1)
    first = mixed[0]
    kinds = {
        'GPS update': [first] + [m for m in mixed[1:] if isinstance(m, GpsMeasurement)],
        'IMU update (yaw + gyro)': [first] + [m for m in mixed if isinstance(m, ImuMeasurement)],
        'odometry update (speed)': [first] + [m for m in mixed
                                              if isinstance(m, SpeedMeasurement)],
    }
    rate = _rate(mixed)
    # one robot: 5 + 50 + 20 = 75 measurements/s; the goal leaves room for 10 robots' worth
    rows.append({'name': 'predict+update rate, mixed GPS/IMU/odom stream', 'value': rate,
                 'unit': 'updates/s', 'goal': '>= 750 (10x one robot)', 'met': rate >= 750,
                 'note': f'{1e6 / rate:.0f} us per measurement'})
    for name, items in kinds.items():
        value = _rate(items, 1.0)
        rows.append({'name': f'predict+update rate, {name}', 'value': value,
                     'unit': 'updates/s', 'goal': '', 'met': None, 'note': ''})
    ekf = UnicycleEkf()
    for m in mixed:
        ekf.process(m)
    start = time.perf_counter()
    count = 0
    while time.perf_counter() - start < 1.0:
        ekf.predicted(ekf.t + 0.05)
        count += 1
    rows.append({'name': 'prediction to publish time (odometry/filtered)',
                 'value': count / (time.perf_counter() - start), 'unit': 'predictions/s',
                 'goal': '>= 200 (10x 20 Hz)', 'met': count >= 200, 'note': ''})
    delayed = sorted(mixed, key=lambda m: m.t + (0.3 if isinstance(m, GpsMeasurement) else 0))
    rate = _rate(delayed)
    rows.append({'name': 'predict+update rate, every GPS fix 0.3 s late (replay)',
                 'value': rate, 'unit': 'updates/s', 'goal': '>= 75 (one robot, real time)',
                 'met': rate >= 75, 'note': 'each late fix replays ~0.3 s of IMU/odometry'})
    return rows


def _rmse(errors):
    return float(np.sqrt(np.mean(np.square(errors))))


def _accuracy_rows():
    rows = []
    for label, model in (('IMU yaw + gyro + odometry', SensorModel()),
                         ('gyro + odometry (no IMU orientation)',
                          SensorModel(imu_orientation=False)),
                         ('gyro only (no orientation, no odometry)',
                          SensorModel(imu_orientation=False, odom=False))):
        items, _ = measurements(240.0, model, seed=3)
        ekf = UnicycleEkf()
        err_ekf, err_gps = [], []
        for m in items:
            ekf.process(m)
            if isinstance(m, GpsMeasurement) and m.t >= 10.0:
                x, y = truth(m.t)[:2]
                err_ekf.append(math.hypot(ekf.x[0] - x, ekf.x[1] - y))
                err_gps.append(math.hypot(m.east - x, m.north - y))
        ratio = _rmse(err_ekf) / _rmse(err_gps)
        rows.append({'name': f'position RMSE EKF / raw GPS, {label}', 'value': ratio,
                     'unit': 'ratio', 'goal': '< 0.5', 'met': ratio < 0.5,
                     'note': f'EKF {_rmse(err_ekf):.2f} m vs GPS {_rmse(err_gps):.2f} m, 240 s'})

    items, _ = measurements(60.0, SensorModel(imu_orientation=False), seed=5)
    ekf = UnicycleEkf(EkfConfig(initial_yaw=wrap_angle(truth(0.0)[2] + 3.0)))
    converged = None
    for m in items:
        ekf.process(m)
        error = abs(wrap_angle(ekf.x[2] - truth(m.t)[2]))
        if error < 0.1 and converged is None:
            converged = m.t
        elif error >= 0.1:
            converged = None
    rows.append({'name': 'yaw convergence from a 3 rad wrong guess (gyro + odometry only)',
                 'value': converged if converged is not None else math.inf, 'unit': 's',
                 'goal': '< 30', 'met': converged is not None and converged < 30.0,
                 'note': 'time after which |yaw error| stays < 0.1 rad'})

    items, _ = measurements(120.0, SensorModel(jumps=[(60.0, 65.0, 20.0, 0.0)]), seed=7)
    ekf = UnicycleEkf()
    rejected = total = 0
    worst = 0.0
    for m in items:
        outcome = ekf.process(m)
        if isinstance(m, GpsMeasurement) and 60.0 <= m.t < 65.0:
            total += 1
            rejected += outcome == core.REJECTED
        if 55.0 <= m.t <= 75.0:
            x, y = truth(m.t)[:2]
            worst = max(worst, math.hypot(ekf.x[0] - x, ekf.x[1] - y))
    rows.append({'name': '20 m multipath jump (5 s): fixes rejected', 'value': rejected / total,
                 'unit': 'fraction', 'goal': '1.0', 'met': rejected == total,
                 'note': f'worst position error meanwhile {worst:.2f} m'})

    for odom in (True, False):
        items, _ = measurements(120.0, SensorModel(outages=[(60.0, 90.0)], odom=odom), seed=9)
        ekf = UnicycleEkf()
        worst, sigma = 0.0, {}
        for m in items:
            ekf.process(m)
            if 60.0 <= m.t < 90.0:
                x, y = truth(m.t)[:2]
                worst = max(worst, math.hypot(ekf.x[0] - x, ekf.x[1] - y))
                sigma.setdefault('start', math.sqrt(ekf.P[0, 0] + ekf.P[1, 1]))
                sigma['end'] = math.sqrt(ekf.P[0, 0] + ekf.P[1, 1])
        label = 'IMU + odometry' if odom else 'IMU only'
        goal = 1.0 if odom else 8.0
        rows.append({'name': f'30 s GPS outage, {label}: worst position error', 'value': worst,
                     'unit': 'm', 'goal': f'< {goal}', 'met': worst < goal,
                     'note': f"position sigma {sigma['start']:.2f} -> {sigma['end']:.2f} m"})
    return rows


def run():
    """Return the benchmark rows."""
    return _speed_rows() + _accuracy_rows()


if __name__ == '__main__':
    for row in run():
        print(row)
