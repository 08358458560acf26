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

"""Simulated sensors and their schedule (no DDS)."""

import math

import numpy as np
import pytest

from region_tracking.core.geodesy import Datum, enu_from_geodetic
from region_tracking.core.geometry import Pose2D, to_global, yaw_from_quaternion
from region_tracking.sim.obstacles import ObstacleMap
from region_tracking.sim.sensors import (GpsSensor, GRAVITY, ImuSensor, LaserScanner,
                                         RobotSensors, TargetSensor, WheelOdometry)
from region_tracking.sim.simulation import SensorRates, Simulation
from region_tracking.sim.world import World, WorldConfig

RNG = np.random.default_rng(0)


def test_perfect_target_sensor_is_exact_and_robot_relative():
    pose = Pose2D(10.0, 10.0, math.pi / 2)
    targets = np.array([[10.0, 15.0], [17.9, 10.0], [18.1, 10.0], [30.0, 30.0]])
    local = TargetSensor().detect(pose, targets, RNG)
    assert local.shape == (2, 2)
    assert np.allclose(to_global(pose, local), targets[:2])
    assert np.allclose(local[0], [5.0, 0.0])  # straight ahead when facing north


def test_target_sensor_misses_clutter_noise_and_occlusion():
    pose = Pose2D(0.0, 0.0, 0.0)
    targets = np.array([[3.0, 0.0]] * 2000)
    rng = np.random.default_rng(1)
    noisy = TargetSensor(noise_std=0.1, miss_prob=0.5).detect(pose, targets, rng)
    assert 850 < len(noisy) < 1150
    assert abs(np.std(noisy[:, 1]) - 0.1) < 0.01
    clutter = [len(TargetSensor(false_alarm_rate=2.0).detect(pose, np.zeros((0, 2)), rng))
               for _ in range(2000)]
    assert abs(np.mean(clutter) - 2.0) < 0.15
    wall = ObstacleMap([[1.5, 0.0, 0.5]])
    hidden = TargetSensor(occlusion=True).detect(pose, np.array([[3.0, 0.0], [0.0, 3.0]]),
                                                 rng, wall)
    assert np.allclose(hidden, [[0.0, 3.0]])
    with pytest.raises(ValueError):
        TargetSensor(miss_prob=1.5)


def test_gps_round_trips_through_the_datum_with_noise_and_dropouts():
    datum = Datum(34.0, -118.0, 10.0)
    fix = GpsSensor(datum, noise_std=0.0, vertical_noise_std=0.0).measure(
        Pose2D(12.0, -7.0, 0.0), RNG)
    east, north, up = enu_from_geodetic(datum, fix.latitude, fix.longitude, fix.altitude)
    assert (east, north, up) == pytest.approx((12.0, -7.0, 0.0), abs=1e-6)
    assert fix.horizontal_variance > 0.0
    rng = np.random.default_rng(2)
    gps = GpsSensor(datum, noise_std=1.0, dropout_prob=0.3)
    fixes = [gps.measure(Pose2D(0.0, 0.0, 0.0), rng) for _ in range(2000)]
    got = [f for f in fixes if f is not None]
    assert 0.25 < 1 - len(got) / len(fixes) < 0.35
    east = [enu_from_geodetic(datum, f.latitude, f.longitude)[0] for f in got]
    assert abs(np.std(east) - 1.0) < 0.08


def test_imu_orientation_rates_and_gravity():
    rng = np.random.default_rng(3)
    imu = ImuSensor(orientation_noise_std=0.0, gyro_noise_std=0.0, gyro_bias=0.01,
                    accel_noise_std=0.0, accel_bias=0.2)
    r = imu.measure(1.0, 0.5, 0.3, 0.4, rng)
    assert yaw_from_quaternion(*r.orientation) == pytest.approx(1.0)
    assert r.angular_velocity == pytest.approx((0.0, 0.0, 0.51))
    assert r.linear_acceleration == pytest.approx((0.5, 0.4, GRAVITY))
    assert r.orientation_variance > 0.0


def test_wheel_odometry_drifts_with_its_errors():
    rng = np.random.default_rng(4)
    odo = WheelOdometry(scale_error=0.05, yaw_rate_bias=0.0, noise_v=0.0, noise_w=0.0)
    for _ in range(100):
        odo.update(1.0, 0.0, 0.1, rng)
    assert odo.pose.x == pytest.approx(10.5)
    assert odo.pose_variance()[0] > WheelOdometry().pose_variance()[0]
    still = WheelOdometry(yaw_rate_bias=0.1)
    still.update(0.0, 0.0, 1.0, rng)
    assert still.pose == Pose2D(0.0, 0.0, 0.0)  # standing still: no drift


def test_laser_sees_obstacles_and_other_robots():
    laser = LaserScanner(num_beams=4, angle_min=0.0, angle_max=1.5 * math.pi, noise_std=0.0,
                         range_max=10.0)
    obstacles = ObstacleMap([[5.0, 0.0, 1.0]])
    others = np.array([[0.0, 3.0, 0.5]])
    ranges = laser.scan(Pose2D(0.0, 0.0, 0.0), obstacles, others, RNG)
    assert ranges[0] == pytest.approx(4.0)      # east: the disc
    assert ranges[1] == pytest.approx(2.5)      # north: the other robot
    assert math.isinf(ranges[2]) and math.isinf(ranges[3])


def test_robot_streams_do_not_depend_on_spawn_order():
    a = RobotSensors('robot1', 5).rng.random(3)
    b = RobotSensors('robot1', 5).rng.random(3)
    c = RobotSensors('robot2', 5).rng.random(3)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_schedule_rates_and_odometry_origin():
    world = World(WorldConfig(), seed=1)
    world.add_robot('r1', Pose2D(10.0, 10.0, 0.5))
    world.add_targets(12)
    sim = Simulation(world, rates=SensorRates(odom=20, imu=50, gps=5, scan=10, detections=5,
                                              truth=5), step=0.02)
    counts = {}
    for reading in sim.advance(10.0):
        counts[reading.kind] = counts.get(reading.kind, 0) + 1
    assert sim.time == pytest.approx(10.0)
    expected = {'odom': 200, 'imu': 500, 'gps': 50, 'scan': 100, 'detections': 50,
                'truth': 50}
    assert set(counts) == set(expected)
    for kind, count in expected.items():  # one more when a due time falls on t = 10 s
        assert count <= counts[kind] <= count + 1, (kind, counts)
    sim.add_robot('r2', Pose2D(20.0, 20.0, 0.0))
    readings = sim.advance(11.0)
    odom = [r for r in readings if r.kind == 'odom' and r.robot == 'r2']
    assert 20 <= len(odom) <= 21 and odom[0].data.pose == Pose2D(0.0, 0.0, 0.0)
    assert sim.remove_robot('r2') and 'r2' not in sim.sensors
    assert 0.0 <= sim.meter.value <= 100.0 and sim.meter.elapsed == pytest.approx(11.0)
