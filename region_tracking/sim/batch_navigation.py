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
Drive every robot of a batch run with the real navigator core (VFH+) on simulated scans.

The navigator node feeds :class:`region_tracking.core.vfh.VfhPlus` with LaserScans and asks it
for a command at its control rate; :class:`VfhFleet` does the same for every robot of a
:class:`~region_tracking.sim.world.World`, with scans ray-cast by the simulated
:class:`~region_tracking.sim.sensors.LaserScanner` against the obstacles and the other robots.
So a batch run in a cluttered world drives as the DDS team does: around walls, and stuck where
VFH+ (a local method) gets stuck, instead of straight through go-to-goal.
"""

from __future__ import annotations

from typing import Optional

import numpy as np
from region_tracking.core.geometry import Pose2D
from region_tracking.core.vfh import VfhParams, VfhPlus
from region_tracking.sim.sensors import LaserScanner
from region_tracking.sim.world import World


class VfhFleet:
    """One VFH+ navigator per robot of a world, fed with simulated scans."""

    def __init__(self, world: World, params: Optional[VfhParams] = None,
                 laser: Optional[LaserScanner] = None, control_period: float = 0.1,
                 seed: int = 0) -> None:
        """
        Start one navigator per robot of world (robots added later get theirs on first use).

        control_period (s): how often scans are taken and commands computed (the navigator
        node's control timer); between two, the last command holds.
        """
        self.world = world
        self.params = params or VfhParams(max_speed=world.config.robot_max_speed,
                                          max_turn_rate=world.config.robot_max_turn_rate,
                                          robot_radius=world.config.robot_radius)
        self.laser = laser or LaserScanner(noise_std=0.0)
        self.control_period = float(control_period)
        self.rng = np.random.default_rng(seed)
        self.navigators: dict[str, VfhPlus] = {}
        self._last_time = -np.inf
        self._command = np.zeros((0, 2))
        self._angles = self.laser.angles()

    def _navigator(self, name: str) -> VfhPlus:
        nav = self.navigators.get(name)
        if nav is None:
            nav = self.navigators[name] = VfhPlus(self.params)
        return nav

    def set_goals(self, goals_xy: np.ndarray) -> None:
        """
        Send every robot (in world.robot_names order) its goal (map frame, (M, 2)).

        As the navigator node does with each goal_pose: a goal near the current one is a
        refresh (a stuck robot stays stuck), any other starts afresh.
        """
        now = self.world.time
        for name, (gx, gy) in zip(self.world.robot_names, np.asarray(goals_xy, dtype=float)):
            self._navigator(name).set_goal(float(gx), float(gy), now)

    def commands(self) -> tuple[np.ndarray, np.ndarray]:
        """Return (v, w) for every robot now: a fresh VFH+ step once per control period."""
        world = self.world
        names = world.robot_names
        if world.time - self._last_time < self.control_period - 1e-9 \
                and len(self._command) == len(names):
            return self._command[:, 0].copy(), self._command[:, 1].copy()
        self._last_time = world.time
        poses = world.robot_poses()
        out = np.zeros((len(names), 2))
        for i, name in enumerate(names):
            nav = self._navigator(name)
            pose = Pose2D(*poses[i])
            ranges = world.obstacles.raycast((pose.x, pose.y), pose.yaw, self._angles,
                                             self.laser.range_max,
                                             extra_circles=world.robot_circles(exclude=name))
            nav.add_scan(pose, self._angles, ranges, self.laser.range_min,
                         self.laser.range_max)
            speed, _ = world.robot_velocity(name)
            cmd = nav.compute(pose, speed, world.time)
            if np.isfinite(cmd.linear) and np.isfinite(cmd.angular):
                out[i] = (cmd.linear, cmd.angular)
        self._command = out
        return out[:, 0].copy(), out[:, 1].copy()
