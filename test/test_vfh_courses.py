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
VFH+ on obstacle courses in the sim world: wall with a gap, corridors, U trap, random fields.

The robot is the sim world's unicycle (acceleration and turn-rate limits, watchdog) with the
sim's 360-beam laser (1 cm noise). The world's own bumper is set to a 1 cm disc, so nothing
hides a collision: after every 50 ms step the test checks that the robot centre is outside
every obstacle inflated by the robot radius (0.4 m). The straight-line controller
(core/motion.drive_towards) runs on the same courses and must collide.

Run with -s to see the numbers (success rate, collisions, path length / straight line).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
import pytest
from region_tracking.core.geometry import Pose2D
from region_tracking.core.motion import drive_towards
from region_tracking.core.vfh import REACHED, STUCK, VfhParams, VfhPlus
from region_tracking.sim.obstacles import ObstacleMap, random_circle_field, wall
from region_tracking.sim.sensors import LaserScanner
from region_tracking.sim.world import World, WorldConfig

PARAMS = VfhParams()
RADIUS = PARAMS.robot_radius
CONTROL_DT = 0.1
SIM_DT = 0.05
T = 0.2                                                 # wall thickness (m)


@dataclass
class Run:
    """The outcome of one drive."""

    status: str
    time: float
    path: float
    straight: float
    collisions: int
    min_clearance: float

    @property
    def ratio(self) -> float:
        """Return path length / straight-line distance."""
        return self.path / self.straight


def drive(obstacles: ObstacleMap, start, goal, controller: str = 'vfh',
          t_max: float = 120.0, seed: int = 0) -> Run:
    """Drive one robot from start (x, y, yaw) to goal (x, y) with 'vfh' or 'straight'."""
    world = World(WorldConfig(bounds=(-30.0, -30.0, 40.0, 40.0), robot_radius=0.01,
                              cmd_timeout=1.0), obstacles=obstacles, seed=seed)
    world.add_robot('r', Pose2D(*start))
    laser = LaserScanner(noise_std=0.01)
    angles = laser.angles()
    rng = np.random.default_rng(seed)
    nav = VfhPlus(PARAMS)
    nav.set_goal(goal[0], goal[1], world.time)
    path, collisions, clearance = 0.0, 0, math.inf
    status = 'timeout'
    while world.time < t_max:
        pose = world.robot_pose('r')
        if controller == 'vfh':
            nav.add_scan(pose, angles, laser.scan(pose, obstacles, np.zeros((0, 3)), rng),
                         laser.range_min, laser.range_max)
            cmd = nav.compute(pose, world.robot_velocity('r')[0], world.time)
            if cmd.status in (REACHED, STUCK):
                status = cmd.status
                break
            v, w = cmd.linear, cmd.angular
        else:
            if math.hypot(goal[0] - pose.x, goal[1] - pose.y) <= PARAMS.goal_tolerance:
                status = REACHED
                break
            v, w = drive_towards(pose, goal, PARAMS.max_speed, PARAMS.max_turn_rate,
                                 goal_tolerance=PARAMS.goal_tolerance)
        world.command('r', v, w)
        for _ in range(int(round(CONTROL_DT / SIM_DT))):
            before = world.robot_pose('r')
            world.step(SIM_DT)
            after = world.robot_pose('r')
            path += math.hypot(after.x - before.x, after.y - before.y)
            gap = float(obstacles.distance([after.x, after.y])[0]) - RADIUS
            clearance = min(clearance, gap)
            collisions += gap < 0.0
        if controller == 'straight' and collisions:
            status = 'collided'
            break
    return Run(status, world.time, path, math.hypot(goal[0] - start[0], goal[1] - start[1]),
               collisions, clearance)


COURSES = {
    # a wall across the way with a 1.6 m gap off the straight line
    'wall_gap': (ObstacleMap(polygons=[wall(5, -8, 5, 0.7, T), wall(5, 2.3, 5, 8, T)]),
                 (0.0, 0.0, 0.0), (10.0, 0.0)),
    # a 2 m corridor (1.8 m clear) whose far end is off axis: the straight line cuts a wall
    'corridor': (ObstacleMap(polygons=[wall(2, -1.1, 12, -1.1, T), wall(2, 1.1, 12, 1.1, T)]),
                 (0.0, 0.0, 0.0), (15.0, 3.0)),
    # an L-shaped 3 m corridor: east, then north round a corner
    'l_corridor_3m': (ObstacleMap(polygons=[
        wall(-1, -1.5, 10, -1.5, T), wall(10, -1.5, 10, 10, T), wall(-1, 1.5, 7, 1.5, T),
        wall(7, 1.5, 7, 10, T), wall(-1, -1.5, -1, 1.5, T)]), (0.0, 0.0, 0.0), (8.5, 8.5)),
    # the same with 2 m (1.8 m clear): a tight corner for r + safety = 0.6 m
    'l_corridor_2m': (ObstacleMap(polygons=[
        wall(-1, -1, 9, -1, T), wall(9, -1, 9, 10, T), wall(-1, 1, 7, 1, T), wall(7, 1, 7, 10, T),
        wall(-1, -1, -1, 1, T)]), (0.0, 0.0, 0.0), (8.0, 8.5)),
}
#: a U open towards the robot with the goal behind it (VFH+ is a local method: stuck fires)
U_TRAP = (ObstacleMap(polygons=[wall(6, -2, 6, 2, T), wall(3, -2, 6, -2, T),
                                wall(3, 2, 6, 2, T)]), (0.0, 0.0, 0.0), (10.0, 0.0))


@pytest.mark.parametrize('name', sorted(COURSES))
def test_course_reached_without_collision_where_straight_line_collides(name):
    obstacles, start, goal = COURSES[name]
    vfh = drive(obstacles, start, goal)
    straight = drive(obstacles, start, goal, 'straight')
    print(f'\n{name}: VFH+ {vfh.status} in {vfh.time:.1f} s, path/straight {vfh.ratio:.3f}, '
          f'collisions {vfh.collisions}, min clearance {vfh.min_clearance:.3f} m; '
          f'straight line: {straight.status} ({straight.collisions} collision steps)')
    assert vfh.status == REACHED
    assert vfh.collisions == 0 and vfh.min_clearance > 0.0
    assert vfh.ratio < 1.6
    assert straight.status == 'collided'


def test_u_trap_fires_stuck_detection_without_collision():
    obstacles, start, goal = U_TRAP
    run = drive(obstacles, start, goal, t_max=PARAMS.stuck_timeout * 4)
    print(f'\nu_trap: VFH+ {run.status} after {run.time:.1f} s, path {run.path:.1f} m, '
          f'collisions {run.collisions}, min clearance {run.min_clearance:.3f} m')
    assert run.status == STUCK
    assert run.collisions == 0


def field(seed: int, min_gap: float) -> ObstacleMap:
    """Return random circle field number seed between start (0, 0) and goal (20, 0)."""
    return random_circle_field(np.random.default_rng(seed), 25, (2.0, -6.0, 18.0, 6.0),
                               (0.3, 1.0), keep_clear=[(0.0, 0.0, 1.5), (20.0, 0.0, 1.5)],
                               min_gap=min_gap)


def test_random_fields_reached_without_collision_straight_line_collides():
    runs, straight = [], []
    for seed in range(50):
        obstacles = field(seed, min_gap=1.6)
        runs.append(drive(obstacles, (0.0, 0.0, 0.0), (20.0, 0.0), seed=seed))
        straight.append(drive(obstacles, (0.0, 0.0, 0.0), (20.0, 0.0), 'straight', seed=seed))
    reached = [r for r in runs if r.status == REACHED]
    ratios = np.array([r.ratio for r in reached])
    collisions = sum(r.collisions for r in runs)
    straight_hit = sum(r.status == 'collided' for r in straight)
    print(f'\n50 random fields (25 discs r 0.3-1.0 m, gaps >= 1.6 m): VFH+ reached '
          f'{len(reached)}/50, collisions {collisions}, min clearance '
          f'{min(r.min_clearance for r in runs):.3f} m, path/straight mean {ratios.mean():.3f} '
          f'max {ratios.max():.3f}, time mean {np.mean([r.time for r in reached]):.1f} s; '
          f'straight line collided on {straight_hit}/50')
    assert collisions == 0
    assert len(reached) >= 48
    assert ratios.mean() < 1.2
    assert straight_hit >= 40


def test_dense_random_fields_never_collide():
    runs = [drive(field(seed, min_gap=1.2), (0.0, 0.0, 0.0), (20.0, 0.0), seed=seed)
            for seed in range(20)]
    reached = sum(r.status == REACHED for r in runs)
    stuck = sum(r.status == STUCK for r in runs)
    print(f'\n20 dense fields (gaps >= 1.2 m = 2 (r + safety)): reached {reached}/20, '
          f'stuck {stuck}/20, collisions {sum(r.collisions for r in runs)}, '
          f'min clearance {min(r.min_clearance for r in runs):.3f} m')
    assert sum(r.collisions for r in runs) == 0
    assert reached + stuck == 20
    assert reached >= 16


def swap_places(starts, goals, t_max=60.0):
    """Run one VFH+ per robot in one world, each seeing the others in its laser."""
    obstacles = ObstacleMap()
    world = World(WorldConfig(bounds=(-30.0, -30.0, 40.0, 40.0), robot_radius=RADIUS,
                              cmd_timeout=1.0), obstacles=obstacles)
    navs = {}
    for i, (start, goal) in enumerate(zip(starts, goals)):
        world.add_robot(f'r{i}', Pose2D(*start))
        navs[f'r{i}'] = VfhPlus(PARAMS)
        navs[f'r{i}'].set_goal(goal[0], goal[1], 0.0)
    laser = LaserScanner(noise_std=0.01)
    rng = np.random.default_rng(0)
    closest, status = math.inf, {}
    while world.time < t_max and not (status and all(s in (REACHED, STUCK)
                                                     for s in status.values())):
        for name, nav in navs.items():
            pose = world.robot_pose(name)
            others = world.robot_circles(exclude=name)
            nav.add_scan(pose, laser.angles(), laser.scan(pose, obstacles, others, rng),
                         laser.range_min, laser.range_max)
            cmd = nav.compute(pose, world.robot_velocity(name)[0], world.time)
            status[name] = cmd.status
            world.command(name, cmd.linear, cmd.angular)
        for _ in range(int(round(CONTROL_DT / SIM_DT))):
            world.step(SIM_DT)
            xy = world.robot_poses()[:, :2]
            gaps = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
            closest = min(closest, float(gaps[~np.eye(len(xy), dtype=bool)].min()))
    return status, world.time, closest


def test_two_robots_head_on_keep_right_and_pass():
    status, t, closest = swap_places([(0.0, 0.0, 0.0), (10.0, 0.0, math.pi)],
                                     [(10.0, 0.0), (0.0, 0.0)])
    print(f'\nhead-on swap: {status} after {t:.1f} s, closest approach {closest:.2f} m')
    assert set(status.values()) == {REACHED}
    assert closest > 2 * RADIUS


def test_four_robots_crossing_never_collide():
    status, t, closest = swap_places(
        [(0.0, 0.0, 0.0), (10.0, 0.0, math.pi), (5.0, -5.0, math.pi / 2),
         (5.0, 5.0, -math.pi / 2)], [(10.0, 0.0), (0.0, 0.0), (5.0, 5.0), (5.0, -5.0)])
    print(f'\nfour-way crossing: {status} after {t:.1f} s, closest approach {closest:.2f} m')
    assert len(status) == 4 and t > 5.0
    assert closest > 2 * RADIUS
    assert set(status.values()) <= {REACHED, STUCK}
