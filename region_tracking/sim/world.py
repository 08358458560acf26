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
The simulated world: a bounded plane with static obstacles, unicycle robots and targets.

Robots are unicycles (Segway RMP: differential drive) with a maximum speed, turn rate and
acceleration; a robot whose last command is older than ``cmd_timeout`` stops, as the RMP's
watchdog makes it. A robot never enters an obstacle or leaves the world: a step that would
collide is refused (the robot stays put and its speed drops to zero, a bumper).

Targets move by one of three models, random, waypoints or groups (sim/targets.py, which
holds them and their motion).

Robots and targets can be added and removed at any time. Everything random comes from numpy
generators seeded from ``seed``: the targets' motion has its own stream, so the same seed
gives the same target trajectories whatever the robots do (common random numbers across the
strategies of an experiment). No rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np

from region_tracking.core.geometry import Pose2D, wrap_angle
from region_tracking.core.metrics import observed_mask
from region_tracking.sim.obstacles import ObstacleMap
from region_tracking.sim.targets import disc_blocked, TARGET_MODELS, Targets

__all__ = ['TARGET_MODELS', 'World', 'WorldConfig']


@dataclass(frozen=True)
class WorldConfig:
    """Size of the world and the motion limits of its robots and targets (SI units)."""

    #: (x_min, y_min, x_max, y_max) of the world, map frame, m.
    bounds: tuple = (0.0, 0.0, 50.0, 50.0)
    #: Robot limits: speed (m/s), turn rate (rad/s), acceleration (m/s^2), disc radius (m).
    robot_max_speed: float = 1.0
    robot_max_turn_rate: float = 1.5
    robot_max_accel: float = 2.0
    robot_radius: float = 0.35
    #: A robot whose last command is older than this (s) stops (the RMP watchdog).
    cmd_timeout: float = 0.5
    #: Target motion model, one of TARGET_MODELS, and its parameters.
    target_model: str = 'random'
    target_speed: float = 0.5
    target_radius: float = 0.25
    heading_change_rate: float = 0.1
    group_size: int = 3
    group_spread: float = 1.5
    group_split_rate: float = 1.0 / 120.0
    group_merge_radius: float = 2.0
    group_join_prob: float = 0.3

    def __post_init__(self) -> None:
        """Refuse values that make no physical sense."""
        x0, y0, x1, y1 = (float(v) for v in self.bounds)
        if not (x1 > x0 and y1 > y0) or not all(map(math.isfinite, (x0, y0, x1, y1))):
            raise ValueError(f'bounds must be finite (x_min, y_min, x_max, y_max), '
                             f'got {self.bounds!r}')
        for name in ('robot_max_speed', 'robot_max_turn_rate', 'robot_max_accel',
                     'robot_radius', 'cmd_timeout', 'target_speed', 'target_radius',
                     'heading_change_rate', 'group_spread', 'group_split_rate',
                     'group_merge_radius', 'group_join_prob'):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name} must be finite and >= 0, got {value!r}')
        if self.target_model not in TARGET_MODELS:
            raise ValueError(f'target_model must be one of {TARGET_MODELS}, '
                             f'got {self.target_model!r}')
        if int(self.group_size) < 1:
            raise ValueError('group_size must be >= 1')


class World:
    """
    The world's state and its step function.

    Robots are addressed by name, targets by the integer id :meth:`add_target` returns.
    Arrays returned by accessors are copies in insertion order.
    """

    def __init__(self, config: WorldConfig = WorldConfig(),
                 obstacles: Optional[ObstacleMap] = None, seed: int = 0) -> None:
        """Build an empty world (no robots, no targets) at time 0."""
        self.config = config
        self.obstacles = obstacles if obstacles is not None else ObstacleMap()
        self.bounds = tuple(float(v) for v in config.bounds)
        self.seed = int(seed)
        streams = np.random.SeedSequence(self.seed).spawn(3)
        #: Placement of robots spawned without a pose.
        self.place_rng = np.random.default_rng(streams[1])
        #: The targets: their motion has its own stream (independent of what the robots do)
        #: and so has their placement.
        self.targets = Targets(config, self.bounds, self.obstacles,
                               np.random.default_rng(streams[0]),
                               np.random.default_rng(streams[2]))
        self.time = 0.0
        # robots
        self._names: list[str] = []
        self._poses = np.zeros((0, 3))
        self._vel = np.zeros((0, 2))          # actual (v, w)
        self._cmd = np.zeros((0, 2))          # commanded (v, w)
        self._cmd_time = np.zeros(0)
        self._accel = np.zeros((0, 2))        # body-frame (forward, lateral) m/s^2

    # -- robots ---------------------------------------------------------------------------

    @property
    def robot_names(self) -> list[str]:
        """Names of the robots in the world, in the order they were added."""
        return list(self._names)

    def has_robot(self, name: str) -> bool:
        """Return True when a robot of that name exists."""
        return name in self._names

    def add_robot(self, name: str, pose: Optional[Pose2D] = None) -> Pose2D:
        """
        Add a robot (at a random free pose when pose is None); return its pose.

        Raises ValueError for a duplicate name, a non-finite pose or a pose in collision.
        """
        if not name or name in self._names:
            raise ValueError(f'robot name {name!r} is empty or already taken')
        if pose is None:
            pose = self._random_free_pose()
        if not pose.is_finite():
            raise ValueError(f'robot pose must be finite, got {pose}')
        if self._collides(np.array([[pose.x, pose.y]]))[0]:
            raise ValueError(f'robot pose {pose} is outside the world or inside an obstacle')
        self._names.append(name)
        self._poses = np.vstack([self._poses, [pose.x, pose.y, wrap_angle(pose.yaw)]])
        self._vel = np.vstack([self._vel, [0.0, 0.0]])
        self._cmd = np.vstack([self._cmd, [0.0, 0.0]])
        self._cmd_time = np.append(self._cmd_time, -math.inf)
        self._accel = np.vstack([self._accel, [0.0, 0.0]])
        return Pose2D(float(pose.x), float(pose.y), wrap_angle(pose.yaw))

    def remove_robot(self, name: str) -> bool:
        """Remove a robot; return False when there was none of that name."""
        if name not in self._names:
            return False
        i = self._names.index(name)
        del self._names[i]
        self._poses = np.delete(self._poses, i, axis=0)
        self._vel = np.delete(self._vel, i, axis=0)
        self._cmd = np.delete(self._cmd, i, axis=0)
        self._cmd_time = np.delete(self._cmd_time, i)
        self._accel = np.delete(self._accel, i, axis=0)
        return True

    def command(self, name: str, v: float, w: float) -> bool:
        """
        Set the velocity (v m/s, w rad/s) a robot is told to drive at, stamped now.

        Non-finite values are refused (returns False; the previous command stays and ages
        out through the watchdog). Values beyond the limits are saturated.
        """
        if name not in self._names or not (math.isfinite(v) and math.isfinite(w)):
            return False
        i = self._names.index(name)
        self._cmd[i] = [v, w]
        self._cmd_time[i] = self.time
        return True

    def command_all(self, v: np.ndarray, w: np.ndarray) -> None:
        """Set the commands of all robots at once (arrays in :attr:`robot_names` order)."""
        v = np.asarray(v, dtype=float).reshape(-1)
        w = np.asarray(w, dtype=float).reshape(-1)
        ok = np.isfinite(v) & np.isfinite(w)
        if ok.all():
            self._cmd[:, 0] = v
            self._cmd[:, 1] = w
            self._cmd_time[:] = self.time
            return
        self._cmd[ok, 0] = v[ok]
        self._cmd[ok, 1] = w[ok]
        self._cmd_time[ok] = self.time

    def robot_pose(self, name: str) -> Pose2D:
        """Return a robot's true pose (map frame)."""
        x, y, yaw = self._poses[self._names.index(name)]
        return Pose2D(float(x), float(y), float(yaw))

    def robot_poses(self) -> np.ndarray:
        """Return all robots' true poses as an (M, 3) array [x, y, yaw]."""
        return self._poses.copy()

    def robot_velocity(self, name: str) -> tuple[float, float]:
        """Return a robot's actual (v m/s, w rad/s)."""
        v, w = self._vel[self._names.index(name)]
        return float(v), float(w)

    def robot_acceleration(self, name: str) -> tuple[float, float]:
        """Return a robot's body-frame (forward, lateral) acceleration of the last step."""
        a, b = self._accel[self._names.index(name)]
        return float(a), float(b)

    def robot_circles(self, exclude: Optional[str] = None) -> np.ndarray:
        """Return the robots' discs as (K, 3) [x, y, r], leaving out robot exclude."""
        keep = [i for i, n in enumerate(self._names) if n != exclude]
        circles = np.zeros((len(keep), 3))
        circles[:, :2] = self._poses[keep, :2]
        circles[:, 2] = self.config.robot_radius
        return circles

    # -- targets --------------------------------------------------------------------------

    @property
    def target_ids(self) -> np.ndarray:
        """Ids of the targets in the world."""
        return self.targets.ids.copy()

    def targets_xy(self) -> np.ndarray:
        """Return the targets' true positions as an (N, 2) array."""
        return self.targets.xy.copy()

    def target_headings(self) -> np.ndarray:
        """Return the targets' headings (rad) as an (N,) array."""
        return self.targets.heading.copy()

    def add_target(self, xy=None) -> int:
        """Add a target (at a random free point when xy is None); return its id."""
        return self.targets.add(xy, self.time)

    def add_targets(self, count: int) -> list[int]:
        """Add count targets at random free points; return their ids."""
        return [self.add_target() for _ in range(int(count))]

    def remove_target(self, tid: int) -> bool:
        """Remove a target by id; return False when there is none."""
        return self.targets.remove(tid)

    def group_of(self) -> np.ndarray:
        """Return each target's group id (model 'groups'; -1 for the other models)."""
        return self.targets.group.copy()

    # -- sensing helpers ------------------------------------------------------------------

    def observed_mask(self, sensing_range: float) -> np.ndarray:
        """Return which targets are within sensing_range of at least one robot."""
        return observed_mask(self._poses[:, :2], self.targets.xy, sensing_range)

    def observed_count(self, sensing_range: float) -> int:
        """Return n(t) of Eq. 1 for sensors of the given range."""
        return int(np.count_nonzero(self.observed_mask(sensing_range)))

    # -- time -----------------------------------------------------------------------------

    def step(self, dt: float) -> None:
        """Advance the world by dt seconds (> 0): robots, then targets."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f'dt must be finite and > 0, got {dt!r}')
        self._step_robots(dt)
        self.targets.step(dt, self.time)
        self.time = round(self.time + dt, 9)  # ns resolution, like ROS time; no drift

    def _step_robots(self, dt: float) -> None:
        # Per robot in plain floats (a team is a handful of robots: numpy's per-call cost
        # would dominate); the arithmetic is that of the elementwise array code, operation
        # for operation, so the trajectories are the same to the last bit.
        cfg = self.config
        count = len(self._names)
        if not count:
            return
        v_max, w_max = cfg.robot_max_speed, cfg.robot_max_turn_rate
        dv_max = cfg.robot_max_accel * dt
        timeout = cfg.cmd_timeout + 1e-9
        poses, commands = self._poses.tolist(), self._cmd.tolist()
        old_v = self._vel[:, 0].tolist()
        stamps = self._cmd_time.tolist()
        new, vel = [], []
        for i in range(count):
            x, y, yaw = poses[i]
            if (self.time - stamps[i]) > timeout:
                v_cmd = w = 0.0
            else:
                v_cmd = min(max(commands[i][0], -v_max), v_max)
                w = min(max(commands[i][1], -w_max), w_max)
            v = old_v[i] + min(max(v_cmd - old_v[i], -dv_max), dv_max)
            yaw_mid = yaw + 0.5 * w * dt
            new.append([x + v * dt * math.cos(yaw_mid), y + v * dt * math.sin(yaw_mid),
                        (yaw + w * dt + math.pi) % (2.0 * math.pi) - math.pi])
            vel.append([v, w])
        new_poses, new_vel = np.array(new), np.array(vel)
        blocked = (new_vel[:, 0] != 0.0) & self._collides(new_poses[:, :2])
        if blocked.any():
            new_poses[blocked, :2] = self._poses[blocked, :2]
            new_vel[blocked, 0] = 0.0
        self._accel = np.empty((count, 2))
        self._accel[:, 0] = (new_vel[:, 0] - self._vel[:, 0]) / dt
        self._accel[:, 1] = new_vel[:, 0] * new_vel[:, 1]
        self._poses = new_poses
        self._vel = new_vel

    # -- geometry helpers -----------------------------------------------------------------

    def _collides(self, xy: np.ndarray) -> np.ndarray:
        """Return True where a robot disc centred at xy would hit a wall or obstacle."""
        return disc_blocked(xy, self.bounds, self.obstacles, self.config.robot_radius)

    def _random_free_pose(self) -> Pose2D:
        x0, y0, x1, y1 = self.bounds
        for _ in range(1000):
            p = np.array([self.place_rng.uniform(x0, x1), self.place_rng.uniform(y0, y1)])
            if not self._collides(p[None, :])[0]:
                return Pose2D(float(p[0]), float(p[1]),
                              float(self.place_rng.uniform(-math.pi, math.pi)))
        raise RuntimeError('no free pose found for a robot')
