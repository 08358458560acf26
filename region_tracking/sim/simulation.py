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
The world plus every robot's sensors on a schedule: what the sim_world node runs.

:class:`Simulation` steps the :class:`~region_tracking.sim.world.World` in fixed steps of
``step`` seconds, keeps the running Observation (Eq. 1), and after each step reports the
sensor readings that fell due as :class:`Reading` items (kind, robot, stamp, data). Each
sensor has its own rate (Hz of simulated time). The node only turns readings into messages.
No rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
import math
from typing import Any, Optional

from region_tracking.core.geometry import compose, Pose2D
from region_tracking.core.metrics import ObservationMeter
from region_tracking.sim.sensors import (GpsSensor, ImuSensor, LaserScanner, RobotSensors,
                                         TargetSensor, WheelOdometry)
from region_tracking.sim.world import World

#: Reading kinds, in the order they are produced within one step.
KINDS = ('odom', 'imu', 'gps', 'scan', 'detections', 'truth')


@dataclass(frozen=True)
class SensorRates:
    """Publication rates (Hz of simulated time); 0 turns a stream off."""

    odom: float = 20.0
    imu: float = 50.0
    gps: float = 5.0
    scan: float = 10.0
    detections: float = 5.0
    truth: float = 5.0

    def __post_init__(self) -> None:
        """Refuse negative or non-finite rates."""
        for kind in KINDS:
            value = getattr(self, kind)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'rate {kind} must be finite and >= 0, got {value!r}')


@dataclass(frozen=True)
class SensorModels:
    """The sensor models every robot gets (each robot has its own copy of the odometry)."""

    targets: TargetSensor = TargetSensor()
    gps: GpsSensor = GpsSensor()
    imu: ImuSensor = ImuSensor()
    odometry: WheelOdometry = field(default_factory=WheelOdometry)
    laser: LaserScanner = LaserScanner()
    #: 'start': odom frame = the robot's pose at spawn (REP 105); 'map': odom starts at the
    #: robot's true map pose, so odom equals map until it drifts.
    odom_origin: str = 'start'

    def __post_init__(self) -> None:
        """Check odom_origin."""
        if self.odom_origin not in ('start', 'map'):
            raise ValueError(f"odom_origin must be 'start' or 'map', got {self.odom_origin!r}")


@dataclass(frozen=True)
class Reading:
    """One sensor reading that fell due: kind (see KINDS), robot name ('' for truth), data."""

    kind: str
    robot: str
    stamp: float
    data: Any


@dataclass
class OdomSnapshot:
    """Wheel odometry at one instant: pose in the odom frame, (v, w), variances."""

    pose: Pose2D
    velocity: tuple
    pose_variance: tuple
    twist_variance: tuple


class Simulation:
    """A world, its robots' sensors and the sensor schedule."""

    def __init__(self, world: World, models: SensorModels = SensorModels(),
                 rates: SensorRates = SensorRates(), step: float = 0.05) -> None:
        """Wrap world (robots already in it get sensors too); step is the world's dt (s)."""
        if not (math.isfinite(step) and step > 0.0):
            raise ValueError(f'step must be finite and > 0, got {step!r}')
        self.world = world
        self.models = models
        self.rates = rates
        self.step_size = float(step)
        self.sensors: dict[str, RobotSensors] = {}
        self._odom_offset: dict[str, Pose2D] = {}
        self._next_due: dict[tuple[str, str], float] = {}
        self._truth_due = world.time
        self.meter = ObservationMeter(models.targets.max_range)
        for name in world.robot_names:
            self._attach(name)

    # -- population -----------------------------------------------------------------------

    def add_robot(self, name: str, pose: Optional[Pose2D] = None) -> Pose2D:
        """Add a robot to the world and give it sensors; return its pose."""
        pose = self.world.add_robot(name, pose)
        self._attach(name)
        return pose

    def remove_robot(self, name: str) -> bool:
        """Remove a robot and its sensors."""
        if not self.world.remove_robot(name):
            return False
        self.sensors.pop(name, None)
        self._odom_offset.pop(name, None)
        for kind in KINDS:
            self._next_due.pop((kind, name), None)
        return True

    def _attach(self, name: str) -> None:
        m = self.models
        self.sensors[name] = RobotSensors(name, self.world.seed, m.targets, m.gps, m.imu,
                                          replace(m.odometry), m.laser)
        start = self.world.robot_pose(name)
        self._odom_offset[name] = start if m.odom_origin == 'map' else Pose2D(0.0, 0.0, 0.0)
        for kind in KINDS[:-1]:
            self._next_due[(kind, name)] = self.world.time

    # -- time -----------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Return the simulated clock: seconds since the world started."""
        return self.world.time

    def step(self) -> list[Reading]:
        """Advance the world one step; return the readings that fell due, in KINDS order."""
        world, dt = self.world, self.step_size
        world.step(dt)
        self.meter.update(world.robot_poses()[:, :2], world.targets_xy(), dt)
        for name, suite in self.sensors.items():
            v, w = world.robot_velocity(name)
            suite.odometry.update(v, w, dt, suite.rng)
        return self._due_readings()

    def advance(self, until: float, max_steps: int = 1000) -> list[Reading]:
        """Step while the next step ends at or before until (at most max_steps)."""
        readings: list[Reading] = []
        steps = 0
        while self.world.time + self.step_size <= until + 1e-9 and steps < max_steps:
            readings += self.step()
            steps += 1
        return readings

    def _due_readings(self) -> list[Reading]:
        now = self.world.time
        out: list[Reading] = []
        for kind in KINDS[:-1]:
            rate = getattr(self.rates, kind)
            if rate <= 0.0:
                continue
            for name in self.world.robot_names:
                key = (kind, name)
                if now + 1e-9 < self._next_due.get(key, now):
                    continue
                due = self._next_due[key] + 1.0 / rate
                self._next_due[key] = due if due > now + 1e-9 else now + 1.0 / rate
                data = self._measure(kind, name)
                if data is not None:
                    out.append(Reading(kind, name, now, data))
        if self.rates.truth > 0.0 and now + 1e-9 >= self._truth_due:
            due = self._truth_due + 1.0 / self.rates.truth
            self._truth_due = due if due > now + 1e-9 else now + 1.0 / self.rates.truth
            out.append(Reading('truth', '', now, None))
        return out

    def _measure(self, kind: str, name: str) -> Any:
        world, suite = self.world, self.sensors[name]
        pose = world.robot_pose(name)
        if kind == 'odom':
            odo = suite.odometry
            pos_var, yaw_var = odo.pose_variance()
            return OdomSnapshot(compose(self._odom_offset[name], odo.pose), odo.velocity,
                                (pos_var, yaw_var),
                                (max(odo.noise_v, 1e-3) ** 2, max(odo.noise_w, 1e-3) ** 2))
        if kind == 'imu':
            v, w = world.robot_velocity(name)
            a_fwd, a_lat = world.robot_acceleration(name)
            return suite.imu.measure(pose.yaw, w, a_fwd, a_lat, suite.rng)
        if kind == 'gps':
            return suite.gps.measure(pose, suite.rng)
        if kind == 'scan':
            return suite.laser.scan(pose, world.obstacles, world.robot_circles(exclude=name),
                                    suite.rng)
        return suite.targets.detect(pose, world.targets_xy(), suite.rng, world.obstacles)

    def observed_count(self) -> int:
        """Return n(t) now: targets within sensing range of at least one robot."""
        return self.world.observed_count(self.models.targets.max_range)

    def truth(self) -> dict:
        """Return the ground truth: robot names and poses, target ids, positions, headings."""
        return {'robots': self.world.robot_names, 'robot_poses': self.world.robot_poses(),
                'target_ids': self.world.target_ids, 'targets': self.world.targets_xy(),
                'target_headings': self.world.target_headings(),
                'observation': self.meter.value, 'observed': self.observed_count()}
