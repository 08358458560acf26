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

Targets move by one of three models (the paper gives no speeds; these defaults are ours):

- ``random`` (default): constant speed 0.5 m/s, a new uniformly random heading at random
  times (Poisson, ``heading_change_rate`` per second), mirror reflection at the walls; a
  target that would enter an obstacle turns to a new random heading instead.
- ``waypoints``: each target walks at its speed to a random free point, then picks another.
- ``groups``: pedestrians walking in groups (Section 4.2): a group's centre follows random
  waypoints, members keep a slot around it; a group splits at random times
  (``group_split_rate``); a group that reached its waypoint heads for another group with
  probability ``group_join_prob``, and two groups whose centres meet
  (``group_merge_radius``) merge.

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

TARGET_MODELS = ('random', 'waypoints', 'groups')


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
        #: Target motion (independent of everything the robots do).
        self.target_rng = np.random.default_rng(streams[0])
        #: Placement of robots spawned without a pose.
        self.place_rng = np.random.default_rng(streams[1])
        self._target_place_rng = np.random.default_rng(streams[2])
        self.time = 0.0
        # robots
        self._names: list[str] = []
        self._poses = np.zeros((0, 3))
        self._vel = np.zeros((0, 2))          # actual (v, w)
        self._cmd = np.zeros((0, 2))          # commanded (v, w)
        self._cmd_time = np.zeros(0)
        self._accel = np.zeros((0, 2))        # body-frame (forward, lateral) m/s^2
        # targets
        self._next_target_id = 0
        self._tid = np.zeros(0, dtype=int)
        self._txy = np.zeros((0, 2))
        self._thead = np.zeros(0)
        self._twaypoint = np.zeros((0, 2))
        self._tgroup = np.zeros(0, dtype=int)
        self._toffset = np.zeros((0, 2))
        # groups (model 'groups'): id -> [centre(2), waypoint(2), merge_after, follow_id]
        self._groups: dict[int, np.ndarray] = {}
        self._next_group_id = 0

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
        return self._tid.copy()

    def targets_xy(self) -> np.ndarray:
        """Return the targets' true positions as an (N, 2) array."""
        return self._txy.copy()

    def target_headings(self) -> np.ndarray:
        """Return the targets' headings (rad) as an (N,) array."""
        return self._thead.copy()

    def add_target(self, xy=None) -> int:
        """Add a target (at a random free point when xy is None); return its id."""
        if xy is None:
            xy = self._random_free_point(self._target_place_rng, self.config.target_radius)
        xy = np.asarray(xy, dtype=float).reshape(2)
        if not np.all(np.isfinite(xy)) or self._target_blocked(xy[None, :])[0]:
            raise ValueError(f'target position {xy.tolist()} is outside the world or blocked')
        tid = self._next_target_id
        self._next_target_id += 1
        rng = self._target_place_rng
        self._tid = np.append(self._tid, tid)
        self._txy = np.vstack([self._txy, xy])
        self._thead = np.append(self._thead, rng.uniform(-math.pi, math.pi))
        self._twaypoint = np.vstack(
            [self._twaypoint, self._random_free_point(rng, self.config.target_radius)])
        self._toffset = np.vstack([self._toffset, [0.0, 0.0]])
        self._tgroup = np.append(self._tgroup, self._group_for_new_target(xy))
        return tid

    def add_targets(self, count: int) -> list[int]:
        """Add count targets at random free points; return their ids."""
        return [self.add_target() for _ in range(int(count))]

    def remove_target(self, tid: int) -> bool:
        """Remove a target by id; return False when there is none."""
        idx = np.flatnonzero(self._tid == int(tid))
        if len(idx) == 0:
            return False
        i = int(idx[0])
        group = int(self._tgroup[i])
        self._tid = np.delete(self._tid, i)
        self._txy = np.delete(self._txy, i, axis=0)
        self._thead = np.delete(self._thead, i)
        self._twaypoint = np.delete(self._twaypoint, i, axis=0)
        self._toffset = np.delete(self._toffset, i, axis=0)
        self._tgroup = np.delete(self._tgroup, i)
        if group in self._groups and not np.any(self._tgroup == group):
            del self._groups[group]
        return True

    def group_of(self) -> np.ndarray:
        """Return each target's group id (model 'groups'; -1 for the other models)."""
        return self._tgroup.copy()

    # -- sensing helpers ------------------------------------------------------------------

    def observed_mask(self, sensing_range: float) -> np.ndarray:
        """Return which targets are within sensing_range of at least one robot."""
        return observed_mask(self._poses[:, :2], self._txy, sensing_range)

    def observed_count(self, sensing_range: float) -> int:
        """Return n(t) of Eq. 1 for sensors of the given range."""
        return int(np.count_nonzero(self.observed_mask(sensing_range)))

    # -- time -----------------------------------------------------------------------------

    def step(self, dt: float) -> None:
        """Advance the world by dt seconds (> 0): robots, then targets."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f'dt must be finite and > 0, got {dt!r}')
        self._step_robots(dt)
        self._step_targets(dt)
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

    def _step_targets(self, dt: float) -> None:
        if len(self._tid) == 0:
            return
        model = self.config.target_model
        if model == 'random':
            self._step_random(dt)
        elif model == 'waypoints':
            self._step_waypoints(dt)
        else:
            self._step_groups(dt)

    def _step_random(self, dt: float) -> None:
        cfg, rng = self.config, self.target_rng
        n = len(self._tid)
        change = np.flatnonzero(rng.random(n) < -math.expm1(-cfg.heading_change_rate * dt))
        if len(change):
            self._thead = self._thead.copy()
            self._thead[change] = rng.uniform(-math.pi, math.pi, len(change))
        step = cfg.target_speed * dt
        direction = np.empty_like(self._txy)
        np.cos(self._thead, out=direction[:, 0])
        np.sin(self._thead, out=direction[:, 1])
        new = self._txy + step * direction
        new, self._thead = self._reflect(new, self._thead)
        if len(self.obstacles.circles) or len(self.obstacles.segments):
            hit = self.obstacles.inside(new, cfg.target_radius)
            if np.any(hit):
                new[hit] = self._txy[hit]
                self._thead[hit] = rng.uniform(-math.pi, math.pi, int(hit.sum()))
        self._txy = new

    def _step_waypoints(self, dt: float) -> None:
        cfg = self.config
        self._txy, arrived = self._walk(self._txy, self._twaypoint, cfg.target_speed * dt)
        for i in np.flatnonzero(arrived):
            self._twaypoint[i] = self._random_free_point(self.target_rng, cfg.target_radius)
        delta = self._twaypoint - self._txy
        self._thead = np.arctan2(delta[:, 1], delta[:, 0])

    def _step_groups(self, dt: float) -> None:
        cfg, rng = self.config, self.target_rng
        # group centres walk to their waypoints
        for gid in sorted(self._groups):
            g = self._groups[gid]
            leader = self._groups.get(int(g[5]))
            if leader is not None:
                g[2:4] = leader[0:2]
            centre, arrived = self._walk(g[None, 0:2], g[None, 2:4], cfg.target_speed * dt)
            g[0:2] = centre[0]
            if arrived[0]:
                g[2:4] = self._random_free_point(rng, cfg.target_radius)
                g[5] = -1.0
                others = [o for o in sorted(self._groups) if o != gid]
                if others and rng.random() < cfg.group_join_prob:
                    g[5] = float(others[int(rng.integers(len(others)))])
        self._split_groups(dt)
        self._merge_groups()
        # members walk (a little faster) to their slot around the centre
        slots = np.array([self._groups[g][0:2] for g in self._tgroup]) + self._toffset
        slots = self._clip_inside(slots, cfg.target_radius)
        old = self._txy
        self._txy, _ = self._walk(self._txy, slots, 1.5 * cfg.target_speed * dt)
        delta = self._txy - old
        moving = np.hypot(delta[:, 0], delta[:, 1]) > 1e-9
        self._thead = np.where(moving, np.arctan2(delta[:, 1], delta[:, 0]), self._thead)

    def _split_groups(self, dt: float) -> None:
        cfg, rng = self.config, self.target_rng
        p_split = -math.expm1(-cfg.group_split_rate * dt)
        for gid in sorted(self._groups):
            members = np.flatnonzero(self._tgroup == gid)
            if len(members) < 2 or rng.random() >= p_split:
                continue
            count = int(rng.integers(1, len(members)))
            leaving = rng.choice(members, size=count, replace=False)
            new_gid = self._new_group(self._txy[leaving].mean(axis=0), rng)
            self._tgroup[leaving] = new_gid
            self._groups[gid][4] = self.time + 30.0
            self._assign_offsets(leaving, rng)

    def _merge_groups(self) -> None:
        cfg = self.config
        ids = sorted(self._groups)
        for a_i, a in enumerate(ids):
            for b in ids[a_i + 1:]:
                if a not in self._groups or b not in self._groups:
                    continue
                ga, gb = self._groups[a], self._groups[b]
                if ga[4] > self.time or gb[4] > self.time:
                    continue
                if math.hypot(ga[0] - gb[0], ga[1] - gb[1]) > cfg.group_merge_radius:
                    continue
                members = np.flatnonzero((self._tgroup == a) | (self._tgroup == b))
                self._tgroup[members] = a
                del self._groups[b]
                self._assign_offsets(members, self.target_rng)

    def _group_for_new_target(self, xy: np.ndarray) -> int:
        if self.config.target_model != 'groups':
            return -1
        rng = self._target_place_rng
        for gid in sorted(self._groups):
            if np.count_nonzero(self._tgroup == gid) < self.config.group_size:
                self._toffset[-1] = self._slot_offset(rng)
                return gid
        return self._new_group(xy, rng)

    def _new_group(self, centre: np.ndarray, rng: np.random.Generator) -> int:
        gid = self._next_group_id
        self._next_group_id += 1
        waypoint = self._random_free_point(rng, self.config.target_radius)
        self._groups[gid] = np.array([centre[0], centre[1], waypoint[0], waypoint[1],
                                      self.time + 30.0, -1.0])
        return gid

    def _slot_offset(self, rng: np.random.Generator) -> np.ndarray:
        spread = self.config.group_spread
        angle = rng.uniform(-math.pi, math.pi)
        radius = spread * math.sqrt(rng.random())
        return np.array([radius * math.cos(angle), radius * math.sin(angle)])

    def _assign_offsets(self, members: np.ndarray, rng: np.random.Generator) -> None:
        for i in members:
            self._toffset[i] = self._slot_offset(rng)

    # -- geometry helpers -----------------------------------------------------------------

    def _walk(self, xy: np.ndarray, goal: np.ndarray, step: float):
        """Move points towards goals by at most step; return (new_xy, arrived)."""
        delta = goal - xy
        dist = np.hypot(delta[:, 0], delta[:, 1])
        arrived = dist <= step
        scale = np.where(arrived, 1.0, step / np.maximum(dist, 1e-12))
        new = xy + delta * scale[:, None]
        if len(self.obstacles.circles) or len(self.obstacles.segments):
            hit = self.obstacles.inside(new, self.config.target_radius)
            new[hit] = xy[hit]
            arrived = arrived | hit  # blocked: pick another waypoint
        return new, arrived

    def _reflect(self, xy: np.ndarray, heading: np.ndarray):
        """Mirror points that crossed a wall back inside; mirror their headings too."""
        x0, y0, x1, y1 = self.bounds
        r = self.config.target_radius
        lo_x, hi_x, lo_y, hi_y = x0 + r, x1 - r, y0 + r, y1 - r
        (min_x, min_y), (max_x, max_y) = xy.min(axis=0), xy.max(axis=0)
        if min_x >= lo_x and max_x <= hi_x and min_y >= lo_y and max_y <= hi_y:
            return xy, heading
        x, y = xy[:, 0].copy(), xy[:, 1].copy()
        heading = heading.copy()
        over = x > hi_x
        x[over] = 2.0 * hi_x - x[over]
        under = x < lo_x
        x[under] = 2.0 * lo_x - x[under]
        heading[over | under] = math.pi - heading[over | under]
        over = y > hi_y
        y[over] = 2.0 * hi_y - y[over]
        under = y < lo_y
        y[under] = 2.0 * lo_y - y[under]
        heading[over | under] = -heading[over | under]
        heading = (heading + math.pi) % (2.0 * math.pi) - math.pi
        return np.column_stack([np.clip(x, lo_x, hi_x), np.clip(y, lo_y, hi_y)]), heading

    def _clip_inside(self, xy: np.ndarray, margin: float) -> np.ndarray:
        x0, y0, x1, y1 = self.bounds
        return np.column_stack([np.clip(xy[:, 0], x0 + margin, x1 - margin),
                                np.clip(xy[:, 1], y0 + margin, y1 - margin)])

    def _outside(self, xy: np.ndarray, margin: float) -> np.ndarray:
        x0, y0, x1, y1 = self.bounds
        return ((xy[:, 0] < x0 + margin) | (xy[:, 0] > x1 - margin)
                | (xy[:, 1] < y0 + margin) | (xy[:, 1] > y1 - margin))

    def _collides(self, xy: np.ndarray) -> np.ndarray:
        """Return True where a robot disc centred at xy would hit a wall or obstacle."""
        r = self.config.robot_radius
        hit = self._outside(xy, r)
        if len(self.obstacles.circles) or len(self.obstacles.segments):
            hit |= self.obstacles.inside(xy, r)
        return hit

    def _target_blocked(self, xy: np.ndarray) -> np.ndarray:
        r = self.config.target_radius
        hit = self._outside(xy, r)
        if len(self.obstacles.circles) or len(self.obstacles.segments):
            hit |= self.obstacles.inside(xy, r)
        return hit

    def _random_free_point(self, rng: np.random.Generator, margin: float) -> np.ndarray:
        x0, y0, x1, y1 = self.bounds
        for _ in range(1000):
            p = np.array([rng.uniform(x0 + margin, x1 - margin),
                          rng.uniform(y0 + margin, y1 - margin)])
            if not self._target_blocked(p[None, :])[0]:
                return p
        raise RuntimeError('no free point found in the world (obstacles fill it?)')

    def _random_free_pose(self) -> Pose2D:
        x0, y0, x1, y1 = self.bounds
        for _ in range(1000):
            p = np.array([self.place_rng.uniform(x0, x1), self.place_rng.uniform(y0, y1)])
            if not self._collides(p[None, :])[0]:
                return Pose2D(float(p[0]), float(p[1]),
                              float(self.place_rng.uniform(-math.pi, math.pi)))
        raise RuntimeError('no free pose found for a robot')
