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
Simulated sensors of one robot: target sensor, GPS, IMU, wheel odometry and a 2-D laser.

Each sensor is a small object holding its parameters (and its state: biases, the odometry's
integrated pose); measurements take the true state from :class:`~region_tracking.sim.world.
World` and a numpy generator, so a seeded run is reproducible. Defaults with zero noise give
the paper's perfect omnidirectional target sensor (8 m). No rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Optional
import zlib

import numpy as np

from region_tracking.core.geodesy import Datum, geodetic_from_enu
from region_tracking.core.geometry import Pose2D, quaternion_from_yaw, to_local, wrap_angle
from region_tracking.sim.obstacles import ObstacleMap

GRAVITY = 9.80665


def _check_nonneg(**values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f'{name} must be finite and >= 0, got {value!r}')


def _check_prob(**values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and 0.0 <= value <= 1.0):
            raise ValueError(f'{name} must be in [0, 1], got {value!r}')


@dataclass(frozen=True)
class TargetSensor:
    """
    An omnidirectional target sensor: positions of the targets within range, robot-relative.

    noise_std adds Gaussian noise (m) per axis; miss_prob drops each true detection;
    false_alarm_rate is the expected number of clutter detections per measurement,
    uniform over the sensed disc; occlusion hides targets behind obstacles.
    """

    max_range: float = 8.0
    noise_std: float = 0.0
    miss_prob: float = 0.0
    false_alarm_rate: float = 0.0
    occlusion: bool = False

    def __post_init__(self) -> None:
        """Validate the parameters."""
        if not (math.isfinite(self.max_range) and self.max_range > 0.0):
            raise ValueError(f'max_range must be finite and > 0, got {self.max_range!r}')
        _check_nonneg(noise_std=self.noise_std, false_alarm_rate=self.false_alarm_rate)
        _check_prob(miss_prob=self.miss_prob)

    def detect(self, pose: Pose2D, targets_xy: np.ndarray, rng: np.random.Generator,
               obstacles: Optional[ObstacleMap] = None) -> np.ndarray:
        """Return the detections (K, 2) in the robot's frame (x forward, y left)."""
        targets = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
        local = to_local(pose, targets)
        seen = np.hypot(local[:, 0], local[:, 1]) <= self.max_range
        if self.occlusion and obstacles is not None and np.any(seen):
            seen &= self._line_of_sight(pose, targets, obstacles)
        if self.miss_prob > 0.0:
            seen &= rng.random(len(seen)) >= self.miss_prob
        out = local[seen]
        if self.noise_std > 0.0 and len(out):
            out = out + rng.normal(0.0, self.noise_std, out.shape)
        if self.false_alarm_rate > 0.0:
            count = int(rng.poisson(self.false_alarm_rate))
            if count:
                radius = self.max_range * np.sqrt(rng.random(count))
                angle = rng.uniform(-math.pi, math.pi, count)
                clutter = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
                out = np.vstack([out, clutter])
                out = out[rng.permutation(len(out))]
        return out

    @staticmethod
    def _line_of_sight(pose: Pose2D, targets: np.ndarray, obstacles: ObstacleMap) -> np.ndarray:
        return line_of_sight((pose.x, pose.y), targets, obstacles)


def line_of_sight(origin_xy, targets_xy: np.ndarray, obstacles: ObstacleMap) -> np.ndarray:
    """Return a bool (N,) array: True where no obstacle lies between origin and the target."""
    targets = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    if len(targets) == 0:
        return np.zeros(0, dtype=bool)
    delta = targets - np.asarray(origin_xy, dtype=float).reshape(2)
    dist = np.hypot(delta[:, 0], delta[:, 1])
    bearings = np.arctan2(delta[:, 1], delta[:, 0])
    ranges = obstacles.raycast(origin_xy, 0.0, bearings, float(dist.max()) + 1.0)
    return ranges >= dist


def observed_in_sight(robots_xy: np.ndarray, targets_xy: np.ndarray, sensing_range: float,
                      obstacles: ObstacleMap) -> np.ndarray:
    """
    Return a bool (N,) array: True for each target within range AND line of sight of a robot.

    The Observation (Eq. 1) of an occluding sensor: core.metrics.observed_mask cut by walls.
    """
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    targets = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    seen = np.zeros(len(targets), dtype=bool)
    for xy in robots:
        near = ~seen & (np.hypot(targets[:, 0] - xy[0], targets[:, 1] - xy[1])
                        <= sensing_range)
        if np.any(near):
            idx = np.nonzero(near)[0]
            seen[idx[line_of_sight(xy, targets[idx], obstacles)]] = True
    return seen


@dataclass(frozen=True)
class GpsFix:
    """One GPS fix: WGS84 latitude, longitude (deg), altitude (m), horizontal variance (m^2)."""

    latitude: float
    longitude: float
    altitude: float
    horizontal_variance: float
    vertical_variance: float


@dataclass(frozen=True)
class GpsSensor:
    """
    A GPS receiver: the true position plus Gaussian noise (m), converted to WGS84.

    dropout_prob is the chance a given fix is missing (the receiver publishes nothing).
    """

    datum: Datum = Datum(34.0205, -118.2856, 0.0)
    noise_std: float = 0.5
    vertical_noise_std: float = 1.0
    dropout_prob: float = 0.0

    def __post_init__(self) -> None:
        """Validate the parameters."""
        _check_nonneg(noise_std=self.noise_std, vertical_noise_std=self.vertical_noise_std)
        _check_prob(dropout_prob=self.dropout_prob)

    def measure(self, pose: Pose2D, rng: np.random.Generator) -> Optional[GpsFix]:
        """Return a fix of the robot at pose (map = ENU at the datum), or None (dropout)."""
        if self.dropout_prob > 0.0 and rng.random() < self.dropout_prob:
            return None
        east = pose.x + (rng.normal(0.0, self.noise_std) if self.noise_std else 0.0)
        north = pose.y + (rng.normal(0.0, self.noise_std) if self.noise_std else 0.0)
        up = rng.normal(0.0, self.vertical_noise_std) if self.vertical_noise_std else 0.0
        lat, lon, alt = geodetic_from_enu(self.datum, east, north, up)
        # a receiver never reports zero variance; keep a 1 cm floor
        return GpsFix(lat, lon, alt, max(self.noise_std, 0.01) ** 2,
                      max(self.vertical_noise_std, 0.01) ** 2)


@dataclass(frozen=True)
class ImuReading:
    """One IMU sample: ENU orientation quaternion, body rates and specific force."""

    orientation: tuple          # (x, y, z, w)
    angular_velocity: tuple     # rad/s, body frame
    linear_acceleration: tuple  # m/s^2, body frame, includes +g on z (REP 145)
    orientation_variance: float
    angular_velocity_variance: float
    linear_acceleration_variance: float


@dataclass(frozen=True)
class ImuSensor:
    """
    An IMU with an AHRS heading: yaw (ENU) with noise, gyro with noise and bias, accelerometer.

    Biases are constant offsets (rad/s, m/s^2) on z rate and forward acceleration.
    """

    orientation_noise_std: float = 0.01
    gyro_noise_std: float = 0.005
    gyro_bias: float = 0.0
    accel_noise_std: float = 0.05
    accel_bias: float = 0.0

    def __post_init__(self) -> None:
        """Validate the parameters."""
        _check_nonneg(orientation_noise_std=self.orientation_noise_std,
                      gyro_noise_std=self.gyro_noise_std,
                      accel_noise_std=self.accel_noise_std)
        if not (math.isfinite(self.gyro_bias) and math.isfinite(self.accel_bias)):
            raise ValueError('biases must be finite')

    def measure(self, yaw: float, yaw_rate: float, accel_forward: float, accel_lateral: float,
                rng: np.random.Generator) -> ImuReading:
        """Return a sample for the true yaw, yaw rate and body-frame planar acceleration."""
        def noise(std: float, size=None):
            return rng.normal(0.0, std, size) if std > 0.0 else (0.0 if size is None
                                                                 else np.zeros(size))
        meas_yaw = wrap_angle(yaw + noise(self.orientation_noise_std))
        gyro = noise(self.gyro_noise_std, 3)
        gyro[2] += yaw_rate + self.gyro_bias
        acc = noise(self.accel_noise_std, 3)
        acc += [accel_forward + self.accel_bias, accel_lateral, GRAVITY]
        return ImuReading(quaternion_from_yaw(meas_yaw), tuple(float(v) for v in gyro),
                          tuple(float(v) for v in acc),
                          max(self.orientation_noise_std, 1e-3) ** 2,
                          max(self.gyro_noise_std, 1e-4) ** 2,
                          max(self.accel_noise_std, 1e-3) ** 2)


@dataclass
class WheelOdometry:
    """
    Wheel odometry: integrates measured (v, w) in the odom frame, so it drifts.

    scale_error multiplies the true speed (wheel radius error), yaw_rate_bias adds to the
    true turn rate (wheel base error), and noise_v / noise_w are per-sample std devs.
    The odom frame starts at the robot's pose where the odometry was created (identity).
    """

    scale_error: float = 0.01
    yaw_rate_bias: float = 0.002
    noise_v: float = 0.01
    noise_w: float = 0.005
    pose: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))
    velocity: tuple = (0.0, 0.0)
    distance: float = 0.0

    def __post_init__(self) -> None:
        """Validate the parameters."""
        _check_nonneg(noise_v=self.noise_v, noise_w=self.noise_w)
        if not (math.isfinite(self.scale_error) and abs(self.scale_error) < 0.5):
            raise ValueError(f'scale_error must be in (-0.5, 0.5), got {self.scale_error!r}')
        if not math.isfinite(self.yaw_rate_bias):
            raise ValueError('yaw_rate_bias must be finite')

    def update(self, v: float, w: float, dt: float, rng: np.random.Generator) -> None:
        """Integrate one step of the true (v, w) over dt with the odometry's errors."""
        mv = v * (1.0 + self.scale_error)
        mw = w + (self.yaw_rate_bias if v != 0.0 or w != 0.0 else 0.0)
        if self.noise_v > 0.0 and v != 0.0:
            mv += rng.normal(0.0, self.noise_v)
        if self.noise_w > 0.0 and (v != 0.0 or w != 0.0):
            mw += rng.normal(0.0, self.noise_w)
        yaw_mid = self.pose.yaw + 0.5 * mw * dt
        self.pose = Pose2D(self.pose.x + mv * dt * math.cos(yaw_mid),
                           self.pose.y + mv * dt * math.sin(yaw_mid),
                           wrap_angle(self.pose.yaw + mw * dt))
        self.velocity = (mv, mw)
        self.distance += abs(mv) * dt

    def pose_variance(self) -> tuple[float, float]:
        """Return a (position m^2, yaw rad^2) variance growing with distance travelled."""
        pos = (0.01 + abs(self.scale_error) + self.noise_v) ** 2 * max(self.distance, 0.1)
        yaw = (0.001 + abs(self.yaw_rate_bias) + self.noise_w) ** 2 * max(self.distance, 0.1)
        return pos, yaw


@dataclass(frozen=True)
class LaserScanner:
    """
    A planar laser ray-cast against the obstacles and the other robots.

    num_beams over [angle_min, angle_max] (rad), ranges in [range_min, range_max] (m), +inf
    where nothing is hit (REP 117), Gaussian range noise.
    """

    num_beams: int = 360
    angle_min: float = -math.pi
    angle_max: float = math.pi - 2.0 * math.pi / 360.0
    range_min: float = 0.05
    range_max: float = 20.0
    noise_std: float = 0.01

    def __post_init__(self) -> None:
        """Validate the parameters."""
        if int(self.num_beams) < 1:
            raise ValueError('num_beams must be >= 1')
        if not (self.angle_max >= self.angle_min and math.isfinite(self.angle_min)
                and math.isfinite(self.angle_max)):
            raise ValueError('need finite angle_min <= angle_max')
        if not (0.0 <= self.range_min < self.range_max and math.isfinite(self.range_max)):
            raise ValueError('need 0 <= range_min < range_max (finite)')
        _check_nonneg(noise_std=self.noise_std)

    @property
    def angle_increment(self) -> float:
        """Angle between consecutive beams (rad)."""
        if self.num_beams == 1:
            return 0.0
        return (self.angle_max - self.angle_min) / (self.num_beams - 1)

    def angles(self) -> np.ndarray:
        """Beam angles relative to the robot's heading (rad)."""
        return self.angle_min + self.angle_increment * np.arange(self.num_beams)

    def scan(self, pose: Pose2D, obstacles: ObstacleMap, others: np.ndarray,
             rng: np.random.Generator) -> np.ndarray:
        """Ray-cast a scan from pose against obstacles and other robots' discs (K, 3)."""
        ranges = obstacles.raycast((pose.x, pose.y), pose.yaw, self.angles(), self.range_max,
                                   extra_circles=others if len(others) else None)
        hit = np.isfinite(ranges)
        if self.noise_std > 0.0 and np.any(hit):
            ranges = ranges.copy()
            ranges[hit] += rng.normal(0.0, self.noise_std, int(hit.sum()))
        ranges[hit] = np.clip(ranges[hit], self.range_min, self.range_max)
        return ranges


@dataclass
class RobotSensors:
    """
    The sensor suite of one robot and its own random stream.

    The stream is seeded from (world seed, robot name), so a robot's measurements do not
    depend on the order robots were spawned in.
    """

    name: str
    seed: int
    targets: TargetSensor = TargetSensor()
    gps: GpsSensor = GpsSensor()
    imu: ImuSensor = ImuSensor()
    odometry: WheelOdometry = field(default_factory=WheelOdometry)
    laser: LaserScanner = LaserScanner()
    rng: np.random.Generator = field(init=False)

    def __post_init__(self) -> None:
        """Seed this robot's stream."""
        self.rng = np.random.default_rng([int(self.seed) & 0xFFFFFFFF,
                                          zlib.crc32(self.name.encode())])
