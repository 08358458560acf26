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
Is the localizer's EKF consistent with the simulated world? NIS and NEES on ground truth.

    python -m region_tracking.sim.ekf_consistency [--duration 600] [--seed 0]

One robot drives in the simulated world (:class:`~region_tracking.sim.simulation.Simulation`,
the sensors and rates the sim_world node uses) from goal to random goal (re-planned like
the planner's) with the navigator's steering law (turn rate ``heading_gain`` x heading
error, capped at ``max_turn_rate``, new command at ``control_rate`` Hz, turn in place
beyond ``turn_in_place_angle``); its GPS, IMU and wheel-odometry readings go, converted as the
localizer node converts them, into :class:`~region_tracking.core.ekf.UnicycleEkf`. Before
each measurement the script computes, from the filter's prediction to the measurement's
stamp, the normalised innovation squared (NIS) of each sensor channel; after it, the
normalised estimation error squared (NEES) of (x, y, yaw) against the true pose. For a
consistent filter the NIS mean is its degrees of freedom (GPS 2, IMU yaw 1, gyro 1, speed
1), the NEES mean is 3, and a 99.9 % gate rejects about 0.1 % of the measurements.
No rclpy, no DDS.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field
import math
from typing import Optional

import numpy as np

from region_tracking.core import ekf as core
from region_tracking.core.ekf import (EkfConfig, GpsMeasurement, ImuMeasurement,
                                      SpeedMeasurement, UnicycleEkf)
from region_tracking.core.geodesy import enu_from_geodetic
from region_tracking.core.geometry import Pose2D, wrap_angle, yaw_from_quaternion
from region_tracking.sim.simulation import SensorModels, SensorRates, Simulation
from region_tracking.sim.world import World, WorldConfig

#: NIS channels and their degrees of freedom.
CHANNELS = {'gps': 2, 'imu_yaw': 1, 'gyro': 1, 'speed': 1}


@dataclass
class Driver:
    """Goal-to-random-goal driving with the navigator's steering law (map frame)."""

    bounds: tuple = (5.0, 5.0, 45.0, 45.0)
    max_speed: float = 1.0
    max_turn_rate: float = 1.2
    heading_gain: float = 2.5
    turn_in_place_angle: float = 1.0
    goal_tolerance: float = 1.0
    #: Every replan_every commands the goal moves elsewhere with switch_prob (the planner
    #: re-plans at 1 Hz and Global Max's peak jumps): this gives the navigator's bang-bang
    #: turn-rate flips (-1.2 -> +1.2 rad/s in one command in ~1 % of commands, as measured
    #: on cmd_vel of a sim_team robot).
    replan_every: int = 10
    switch_prob: float = 0.6
    goal: Optional[tuple] = None
    commands: int = 0

    def command(self, x: float, y: float, yaw: float,
                rng: np.random.Generator) -> tuple[float, float]:
        """Return (v, w) towards the current goal; pick a new one when reached or re-planned."""
        x0, y0, x1, y1 = self.bounds
        self.commands += 1
        if self.replan_every and self.commands % self.replan_every == 0 \
                and rng.random() < self.switch_prob:
            self.goal = None
        if self.goal is None or math.hypot(self.goal[0] - x, self.goal[1] - y) \
                < self.goal_tolerance:
            self.goal = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
        error = wrap_angle(math.atan2(self.goal[1] - y, self.goal[0] - x) - yaw)
        w = max(-self.max_turn_rate, min(self.max_turn_rate, self.heading_gain * error))
        v = 0.0 if abs(error) > self.turn_in_place_angle else \
            self.max_speed * math.cos(error)
        return v, w


@dataclass
class Consistency:
    """NIS per channel (before the update), NEES of (x, y, yaw), outcomes per sensor."""

    nis: dict = field(default_factory=lambda: {name: [] for name in CHANNELS})
    nees: list = field(default_factory=list)
    outcomes: dict = field(default_factory=dict)

    def count(self, sensor: str, outcome: str) -> None:
        """Count one outcome of one sensor ('gps', 'imu', 'odom')."""
        per = self.outcomes.setdefault(sensor, {})
        per[outcome] = per.get(outcome, 0) + 1

    def rejection_rate(self, sensor: str) -> float:
        """Return the fraction of sensor's measurements the gate rejected (or reset on)."""
        per = self.outcomes.get(sensor, {})
        total = sum(per.values())
        bad = per.get(core.REJECTED, 0) + per.get(core.RESET, 0)
        return bad / total if total else 0.0

    def summary(self) -> dict:
        """Return {'nis_<channel>': mean, 'nees': mean, 'reject_<sensor>': rate, ...}."""
        out = {}
        for name, values in self.nis.items():
            if values:
                out[f'nis_{name}'] = float(np.mean(values))
                out[f'nis_{name}_p999'] = float(np.quantile(values, 0.999))
        out['nees'] = float(np.mean(self.nees)) if self.nees else math.nan
        for sensor in self.outcomes:
            out[f'reject_{sensor}'] = self.rejection_rate(sensor)
            out[f'count_{sensor}'] = sum(self.outcomes[sensor].values())
        return out


def _nis(innovation: np.ndarray, S: np.ndarray) -> float:  # noqa: N803
    return float(innovation @ np.linalg.solve(S, innovation))


def innovations(ekf: UnicycleEkf, m, out: Consistency) -> None:
    """Record the NIS of m's channels against the filter's prediction to m.t."""
    if not ekf.initialized or m.t < ekf.t:
        return
    x, P = ekf.predicted(m.t)
    floor = ekf.config.min_variance
    if isinstance(m, GpsMeasurement):
        h, H = core.gps_model(x, ekf.config.gps_antenna)
        innovation = np.array([m.east, m.north]) - h.reshape(-1)
        S = H @ P @ H.T + m.covariance + np.eye(2) * floor
        out.nis['gps'].append(_nis(innovation, S))
    elif isinstance(m, ImuMeasurement):
        if m.yaw is not None:
            r = wrap_angle(m.yaw - x[core.YAW])
            out.nis['imu_yaw'].append(r * r / (P[core.YAW, core.YAW]
                                               + max(m.yaw_variance, floor)))
        if m.yaw_rate is not None:
            r = m.yaw_rate - x[core.W] - x[core.BIAS]
            s = (P[core.W, core.W] + P[core.BIAS, core.BIAS] + 2.0 * P[core.W, core.BIAS]
                 + max(m.yaw_rate_variance, floor))
            out.nis['gyro'].append(r * r / s)
    elif isinstance(m, SpeedMeasurement):
        r = m.speed - x[core.V]
        out.nis['speed'].append(r * r / (P[core.V, core.V] + max(m.variance, floor)))


def nees(ekf: UnicycleEkf, truth) -> float:
    """Return the NEES of the filter's (x, y, yaw) at its time against the true pose."""
    x, P = ekf.x, ekf.P
    error = np.array([x[core.X] - truth.x, x[core.Y] - truth.y,
                      wrap_angle(x[core.YAW] - truth.yaw)])
    block = P[np.ix_([core.X, core.Y, core.YAW], [core.X, core.Y, core.YAW])]
    return _nis(error, block)


def measurements_of(reading, datum) -> list:
    """Convert one sim Reading into the localizer's measurements (as the node converts)."""
    data, t = reading.data, reading.stamp
    if reading.kind == 'gps':
        east, north, _ = enu_from_geodetic(datum, data.latitude, data.longitude,
                                           data.altitude)
        cov = np.eye(2) * data.horizontal_variance + np.eye(2) * 1e-6
        return [GpsMeasurement(t, east, north, cov)]
    if reading.kind == 'imu':
        yaw = yaw_from_quaternion(*data.orientation)
        return [ImuMeasurement(t, yaw, data.orientation_variance, data.angular_velocity[2],
                               data.angular_velocity_variance)]
    if reading.kind == 'odom':
        return [SpeedMeasurement(t, float(data.velocity[0]), float(data.twist_variance[0]))]
    return []


def run(duration: float = 600.0, seed: int = 0, config: EkfConfig = EkfConfig(),
        models: SensorModels = SensorModels(), rates: SensorRates = SensorRates(),
        driver: Optional[Driver] = None, control_rate: float = 10.0,
        step: float = 0.05, settle: float = 10.0) -> Consistency:
    """Drive one robot for duration simulated seconds; return the filter's consistency."""
    rates = SensorRates(odom=rates.odom, imu=rates.imu, gps=rates.gps, scan=0.0,
                        detections=0.0, truth=0.0)
    world = World(WorldConfig(), seed=seed)
    rng = np.random.default_rng(seed + 7)
    start = (float(rng.uniform(10, 40)), float(rng.uniform(10, 40)),
             float(rng.uniform(-math.pi, math.pi)))
    world.add_robot('r', Pose2D(*start))
    sim = Simulation(world, models, rates, step=step)
    driver = driver or Driver()
    ekf = UnicycleEkf(config)
    out = Consistency()
    next_command = 0.0
    sensor_of = {'gps': 'gps', 'imu': 'imu', 'odom': 'odom'}
    while sim.time < duration:
        if sim.time + 1e-9 >= next_command:
            pose = world.robot_pose('r')
            world.command('r', *driver.command(pose.x, pose.y, pose.yaw, rng))
            next_command += 1.0 / control_rate
        for reading in sim.step():
            for m in measurements_of(reading, models.gps.datum):
                if ekf.initialized and m.t - ekf.started_at >= settle:
                    innovations(ekf, m, out)
                outcome = ekf.process(m)
                if ekf.initialized and m.t - ekf.started_at >= settle:
                    out.count(sensor_of[reading.kind], outcome)
                    out.nees.append(nees(ekf, world.robot_pose('r')))
    return out


def main(argv: Optional[list] = None) -> int:
    """Print the consistency summary of one run."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--duration', type=float, default=600.0)
    parser.add_argument('--seed', type=int, default=0)
    options = parser.parse_args(argv)
    result = run(options.duration, options.seed).summary()
    for key, value in result.items():
        print(f'{key:20s} {value:.4g}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
