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

"""The sim_world node's parameters, each declared once (see region_tracking.core.params)."""

from __future__ import annotations

from dataclasses import dataclass
import math
import re
from typing import Optional

from region_tracking.core.geodesy import Datum
from region_tracking.core.params import param, validate as validate_params
from region_tracking.sim.world import TARGET_MODELS

NAME_RE = re.compile(r'^[A-Za-z][A-Za-z0-9_]*$')
#: Coordinates (m) of anything in the simulated world stay within this of the origin.
MAX_COORDINATE = 1e5


def _flat_reason(name: str, value, multiple: int) -> Optional[str]:
    items = [float(v) for v in value]
    if items in ([], [0.0]) or len(items) % multiple == 0:
        return None
    return f'{name} must be a multiple of {multiple} numbers (or [0.0] = none), got {value!r}'


def _polygon_reason(text: str) -> Optional[str]:
    try:
        nums = [float(v) for v in str(text).replace(',', ' ').split()]
    except ValueError:
        return f'polygons are strings of numbers "x y x y x y ...", got {text!r}'
    if len(nums) < 6 or len(nums) % 2 or not all(math.isfinite(v) for v in nums):
        return f'a polygon needs >= 3 finite x y pairs, got {text!r}'
    if any(abs(v) > MAX_COORDINATE for v in nums):
        return f'polygon coordinates must be within {MAX_COORDINATE:g} m, got {text!r}'
    return None


@dataclass
class SimWorldNodeConfig:
    """Everything the sim_world node is configured with (all read-only but the time factor)."""

    robot_names: list = param(['robot1', 'robot2', 'robot3'], 'Robots present at start (each '
                              'gets <name>/... topics); names [A-Za-z][A-Za-z0-9_]*, no '
                              'repeats.', read_only=True)
    robot_poses: list = param([0.0], 'Initial poses, flat [x, y, yaw, ...] (map, m, rad), one '
                              'triple per robot_names entry; [0.0] = random free poses.',
                              low=-MAX_COORDINATE, high=MAX_COORDINATE, read_only=True)
    world_bounds: list = param([0.0, 0.0, 50.0, 50.0], 'World rectangle [x_min, y_min, x_max, '
                               'y_max] (map).', unit='m', low=-MAX_COORDINATE,
                               high=MAX_COORDINATE, length=4, read_only=True)
    obstacle_circles: list = param([0.0], 'Static discs, flat [x, y, r, ...]; [0.0] = none.',
                                   unit='m', low=-MAX_COORDINATE, high=MAX_COORDINATE,
                                   read_only=True)
    obstacle_rectangles: list = param([0.0], 'Static boxes, flat [x_min, y_min, x_max, y_max, '
                                      '...]; [0.0] = none.', unit='m', low=-MAX_COORDINATE,
                                      high=MAX_COORDINATE, read_only=True)
    obstacle_polygons: list = param([''], 'Static polygons, one string "x y x y x y ..." each.',
                                    read_only=True)
    num_targets: int = param(12, 'Targets placed at random at start.', low=0, high=10000,
                             read_only=True)
    target_model: str = param('random', 'Target motion model.', choices=TARGET_MODELS,
                              read_only=True)
    target_speed: float = param(0.5, 'Target walking speed.', unit='m/s', low=0.0, high=50.0,
                                read_only=True)
    heading_change_rate: float = param(0.1, "Random heading changes per second ('random').",
                                       unit='1/s', low=0.0, high=100.0, read_only=True)
    seed: int = param(0, 'Random seed: same seed, same world.', low=0, high=2 ** 31 - 1,
                      read_only=True)
    step: float = param(0.05, 'World time step (simulated).', unit='s', low=0.001, high=0.5,
                        read_only=True)
    real_time_factor: float = param(1.0, 'Simulated seconds per wall second (1x and faster).',
                                    low=0.1, high=100.0)
    publish_clock: bool = param(False, 'Publish /clock with the world time (for '
                                'use_sim_time).', read_only=True)
    robot_max_speed: float = param(1.0, 'Robot speed limit.', unit='m/s', low=0.01, high=20.0,
                                   read_only=True)
    robot_max_turn_rate: float = param(1.5, 'Robot turn-rate limit.', unit='rad/s', low=0.01,
                                       high=20.0, read_only=True)
    robot_max_accel: float = param(2.0, 'Robot acceleration limit.', unit='m/s^2', low=0.01,
                                   high=100.0, read_only=True)
    robot_radius: float = param(0.35, 'Robot disc radius for collisions and scans.', unit='m',
                                low=0.01, high=10.0, read_only=True)
    cmd_timeout: float = param(0.5, 'A robot stops when its cmd_vel is older than this (sim '
                               'time).', unit='s', low=0.01, high=60.0, read_only=True)
    sensing_range: float = param(8.0, 'Target sensor range; also the Observation range.',
                                 unit='m', low=0.1, high=1000.0, read_only=True)
    detection_noise_std: float = param(0.0, 'Detection position noise (per axis).', unit='m',
                                       low=0.0, high=100.0, read_only=True)
    detection_miss_prob: float = param(0.0, 'Chance a target in range is missed.', low=0.0,
                                       high=1.0, read_only=True)
    detection_false_alarm_rate: float = param(0.0, 'Expected clutter detections per message.',
                                              low=0.0, high=1000.0, read_only=True)
    detection_occlusion: bool = param(False, 'Obstacles hide targets behind them.',
                                      read_only=True)
    gps_datum: list = param([34.0205, -118.2856, 0.0], 'Map origin [lat deg, lon deg, alt m] '
                            '(WGS84); latitude within +-90, longitude +-180.', low=-180.0,
                            high=10000.0, length=3, read_only=True)
    gps_noise_std: float = param(0.5, 'GPS horizontal noise.', unit='m', low=0.0, high=1000.0,
                                 read_only=True)
    gps_dropout_prob: float = param(0.0, 'Chance a GPS fix is missing.', low=0.0, high=1.0,
                                    read_only=True)
    imu_orientation_noise_std: float = param(0.01, 'IMU yaw noise.', unit='rad', low=0.0,
                                             high=math.pi, read_only=True)
    imu_gyro_noise_std: float = param(0.005, 'Gyro noise.', unit='rad/s', low=0.0, high=10.0,
                                      read_only=True)
    imu_gyro_bias: float = param(0.0, 'Gyro z bias.', unit='rad/s', low=-1.0, high=1.0,
                                 read_only=True)
    imu_accel_noise_std: float = param(0.05, 'Accelerometer noise.', unit='m/s^2', low=0.0,
                                       high=100.0, read_only=True)
    imu_accel_bias: float = param(0.0, 'Accelerometer forward bias.', unit='m/s^2', low=-5.0,
                                  high=5.0, read_only=True)
    odom_scale_error: float = param(0.01, 'Wheel odometry speed scale error (fraction).',
                                    low=-0.4, high=0.4, read_only=True)
    odom_yaw_rate_bias: float = param(0.002, 'Wheel odometry turn-rate bias.', unit='rad/s',
                                      low=-1.0, high=1.0, read_only=True)
    odom_noise_v: float = param(0.01, 'Wheel odometry speed noise.', unit='m/s', low=0.0,
                                high=10.0, read_only=True)
    odom_noise_w: float = param(0.005, 'Wheel odometry turn-rate noise.', unit='rad/s',
                                low=0.0, high=10.0, read_only=True)
    odom_origin: str = param('start', "Odom frame origin: 'start' (REP 105: the spawn pose) or "
                             "'map' (odom = map pose at spawn).", choices=('start', 'map'),
                             read_only=True)
    scan_beams: int = param(360, 'Laser beams over 360 degrees.', low=1, high=4096,
                            read_only=True)
    scan_range_max: float = param(20.0, 'Laser maximum range.', unit='m', low=0.1, high=1000.0,
                                  read_only=True)
    scan_noise_std: float = param(0.01, 'Laser range noise.', unit='m', low=0.0, high=10.0,
                                  read_only=True)
    odom_rate: float = param(20.0, 'odom rate (sim time; 0 = off).', unit='Hz', low=0.0,
                             high=200.0, read_only=True)
    imu_rate: float = param(50.0, 'imu/data rate (sim time; 0 = off).', unit='Hz', low=0.0,
                            high=400.0, read_only=True)
    gps_rate: float = param(5.0, 'gps/fix rate (sim time; 0 = off).', unit='Hz', low=0.0,
                            high=50.0, read_only=True)
    scan_rate: float = param(10.0, 'scan rate (sim time; 0 = off).', unit='Hz', low=0.0,
                             high=50.0, read_only=True)
    detections_rate: float = param(5.0, 'detections rate (sim time; 0 = off).', unit='Hz',
                                   low=0.0, high=50.0, read_only=True)
    truth_rate: float = param(5.0, 'Ground truth, markers and Observation rate (sim time).',
                              unit='Hz', low=0.0, high=50.0, read_only=True)
    frame_prefix: bool = param(False, 'Prefix child frames with the robot name '
                               "('robot1/base_link') instead of plain 'base_link' / 'odom'.",
                               read_only=True)
    map_resolution: float = param(0.25, 'Cell size of the obstacle map published once on '
                                  '/map (nav_msgs/OccupancyGrid, reliable, transient local, '
                                  'as map_server publishes it).', unit='m', low=0.05,
                                  high=10.0, read_only=True)

    def validate(self) -> None:
        """Raise ValueError for a value out of range, or names, lists, polygons, datum invalid."""
        validate_params(self)
        names = list(self.robot_names)
        if not all(isinstance(v, str) and NAME_RE.match(v) for v in names):
            raise ValueError(f'robot_names must be a list of robot names '
                             f'([A-Za-z][A-Za-z0-9_]*), got {names!r}')
        if len(set(names)) != len(names):
            raise ValueError(f'robot_names must not repeat a name, got {names!r}')
        for name, multiple in (('robot_poses', 3), ('obstacle_circles', 3),
                               ('obstacle_rectangles', 4)):
            reason = _flat_reason(name, getattr(self, name), multiple)
            if reason:
                raise ValueError(reason)
        for text in self.obstacle_polygons:
            reason = _polygon_reason(text) if text else None
            if reason:
                raise ValueError(f'obstacle_polygons: {reason}')
        Datum(*[float(v) for v in self.gps_datum])
