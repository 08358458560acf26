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

"""VFH+ step by step: grid, histograms, valleys, cost, speed, goal, blocked and stuck."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from region_tracking.core.geometry import Pose2D
from region_tracking.core.vfh import (binary_histogram, BLOCKED, candidate_directions,
                                      CertaintyGrid, DRIVING, IDLE, masked_histogram,
                                      primary_histogram, REACHED, sector_distance,
                                      select_direction, STUCK, turning_limits, valleys,
                                      VfhParams, VfhPlus)
from region_tracking.sim.obstacles import Circle, ObstacleMap, wall

ANGLES = np.linspace(-math.pi, math.pi, 360, endpoint=False)


def scan(world, pose, max_range=10.0):
    """Return the 360-beam scan of world seen from pose."""
    return world.raycast((pose.x, pose.y), pose.yaw, ANGLES, max_range)


def test_params_defaults_and_validation():
    p = VfhParams()
    assert p.sectors == 72 and p.enlarged_radius == pytest.approx(0.6)
    assert p.magnitude_a - p.magnitude_b * p.d_max ** 2 == pytest.approx(1.0)
    assert p.mu_target > p.mu_heading + p.mu_previous    # goal-seeking condition
    for bad in ({'window_cells': 60}, {'sector_deg': 7.0}, {'tau_low': 5000.0},
                {'robot_radius': math.nan}, {'speed_density_max': 100.0},
                {'window_cells': 61.5}, {'max_speed': -1.0}, {'mask_certainty': 99}):
        with pytest.raises(ValueError):
            VfhParams(**bad)


def test_sector_distance_is_circular():
    assert sector_distance(1, 71, 72) == 2
    assert sector_distance(0, 36, 72) == 36
    np.testing.assert_allclose(sector_distance([70.5, 3.0], 1.0, 72), [2.5, 2.0])


def test_grid_hits_clears_and_scrolls():
    p = VfhParams()
    grid = CertaintyGrid(p)
    robot = Pose2D(0.05, 0.05, 0.0)
    grid.add_scan(robot, [0.0], [1.2], 0.05, 10.0)
    cells, c = grid.occupied()
    np.testing.assert_allclose(cells, [[1.25, 0.05]])
    assert c.tolist() == [p.hit_increment]
    # a later beam that passes through the cell clears it, HIMM style
    for _ in range(5):
        grid.add_scan(robot, [0.0], [math.inf], 0.05, 10.0)
    assert len(grid.occupied()[0]) == 0
    grid.add_scan(robot, [0.0], [1.2], 0.05, 10.0)
    # the robot moves 1 m: the cell stays where it is in the world
    grid.recentre(1.05, 0.05)
    np.testing.assert_allclose(grid.occupied()[0], [[1.25, 0.05]])
    # a hit beyond the active window is not stored
    grid.add_scan(robot, [0.5], [3.0], 0.05, 10.0)
    assert len(grid.occupied()[0]) == 1
    grid.recentre(100.0, 0.0)
    assert len(grid.occupied()[0]) == 0


def test_grid_ignores_garbage_beams():
    grid = CertaintyGrid(VfhParams())
    used = grid.add_scan(Pose2D(0.0, 0.0, 0.0), [0.0, 0.1, 0.2, 0.3], [math.nan, 0.01, -1.0, 1.5],
                         0.05, 10.0)
    assert used == 1
    assert grid.add_scan(Pose2D(math.nan, 0.0, 0.0), [0.0], [1.0], 0.05, 10.0) == 0
    assert grid.add_scan(Pose2D(0.0, 0.0, 0.0), [0.0, 1.0], [1.0], 0.05, 10.0) == 0


def test_primary_histogram_enlargement_and_magnitude():
    p = VfhParams()
    hp, d, beta = primary_histogram([[1.2, 0.0]], [15.0], (0.0, 0.0), p)
    gamma = math.degrees(math.asin(p.enlarged_radius / 1.2))
    covered = np.flatnonzero(hp > 0) * p.sector_deg
    covered = np.where(covered > 180, covered - 360, covered)
    assert max(abs(covered)) <= gamma and max(abs(covered)) > gamma - p.sector_deg
    assert hp.max() == pytest.approx(15.0 ** 2 * (p.magnitude_a - p.magnitude_b * 1.44))
    # a cell inside the hard radius (robot radius + half a cell diagonal) blocks the half plane
    hp, _, _ = primary_histogram([[0.0, 0.3]], [15.0], (0.0, 0.0), p)
    assert np.count_nonzero(hp) == 37
    # a cell in the safety margin blocks only what the robot's own disc would hit
    hp, _, _ = primary_histogram([[0.0, 0.55]], [15.0], (0.0, 0.0), p)
    half = math.degrees(math.asin((p.robot_radius + math.sqrt(0.5) * p.cell_size) / 0.55))
    assert np.count_nonzero(hp) == 2 * int(half // p.sector_deg) + 1
    assert primary_histogram(np.zeros((0, 2)), np.zeros(0), (0, 0), p)[0].sum() == 0.0


def test_binary_histogram_hysteresis():
    primary = np.array([0.0, 2000.0, 4000.0])
    first = binary_histogram(primary, None, 1500.0, 3000.0)
    assert first.tolist() == [False, True, True]
    middle = np.array([2000.0, 2000.0, 2000.0])
    assert binary_histogram(middle, np.array([False, True, True]), 1500.0, 3000.0).tolist() \
        == [False, True, True]
    assert binary_histogram(np.array([1000.0, 3500.0, 2000.0]), np.array([True, False, False]),
                            1500.0, 3000.0).tolist() == [False, True, False]


def test_turning_limits_mask_the_side_of_a_close_obstacle():
    p = VfhParams()
    pose = Pose2D(0.0, 0.0, 0.0)
    cell = np.array([[0.3, -0.9]])                   # right of the robot, near the right circle
    beta = np.mod(np.arctan2(cell[:, 1], cell[:, 0]), 2 * math.pi)
    phi_r, phi_l = turning_limits(cell, beta, pose, speed=0.8, params=p)
    assert phi_r == pytest.approx(math.atan2(-0.9, 0.3)) and phi_l == math.pi
    masked = masked_histogram(np.zeros(72, dtype=bool), 0.0, phi_r, phi_l, p)
    rel = np.degrees(np.arange(72) * p.alpha)
    rel = np.where(rel >= 180, rel - 360, rel)
    assert np.all(masked[rel <= math.degrees(phi_r)]) and not np.any(masked[rel > -60])
    # standing still a differential drive may turn anywhere
    assert turning_limits(cell, beta, pose, 0.0, p) == (-math.pi, math.pi)


def test_valleys_wrap_and_candidates():
    blocked = np.ones(72, dtype=bool)
    blocked[[70, 71, 0, 1]] = False                  # narrow valley across sector 0
    blocked[20:50] = False                           # wide valley (30 sectors)
    assert valleys(blocked) == [(20, 49), (70, 1)]
    p = VfhParams()
    cands = candidate_directions(blocked, target_sector=30.0, params=p)
    assert sorted(cands) == sorted([71.5, 28.0, 41.0, 30.0])
    # target outside the wide valley's inner part is not a candidate itself
    assert 25.0 not in candidate_directions(blocked, 25.0, p)
    assert valleys(np.ones(72, dtype=bool)) == [] and valleys(np.zeros(72, dtype=bool)) == \
        [(0, 71)]
    assert candidate_directions(np.zeros(72, dtype=bool), 12.3, p) == [12.3]


def test_cost_prefers_target_then_previous():
    p = VfhParams()
    assert select_direction([10.0, 30.0], 12.0, 30.0, 30.0, p) == 10.0
    assert select_direction([10.0, 14.0], 12.0, 14.0, 14.0, p) == 14.0
    assert select_direction([], 0.0, 0.0, 0.0, p) is None
    # a tie goes to the right of the heading (keep right), whichever way the robot faces
    assert select_direction([8.0, 64.0], 0.0, 0.0, 0.0, p) == 64.0
    assert select_direction([44.0, 28.0], 36.0, 36.0, 36.0, p) == 28.0


def test_free_space_drives_straight_at_goal():
    nav = VfhPlus()
    pose = Pose2D(0.0, 0.0, 0.0)
    assert nav.compute(pose, 0.0, 0.0).status == IDLE
    assert nav.set_goal(10.0, 0.0, 0.0)
    nav.add_scan(pose, ANGLES, np.full(360, math.inf), 0.05, 10.0)
    cmd = nav.compute(pose, 0.0, 0.1)
    assert cmd.status == DRIVING and cmd.linear == pytest.approx(VfhParams().max_speed)
    assert cmd.angular == pytest.approx(0.0) and cmd.direction == pytest.approx(0.0)
    assert not nav.set_goal(math.nan, 0.0, 0.0)


def test_obstacle_ahead_turns_aside_and_goal_stops():
    world = ObstacleMap([Circle(1.5, 0.0, 0.4)])
    nav = VfhPlus()
    pose = Pose2D(0.0, 0.0, 0.0)
    nav.set_goal(6.0, 0.0, 0.0)
    nav.add_scan(pose, ANGLES, scan(world, pose), 0.05, 10.0)
    cmd = nav.compute(pose, 0.0, 0.0)
    blocked_half = math.asin((0.4 + 0.6) / 1.5)
    assert abs(cmd.direction) > blocked_half - math.radians(5.0)
    assert nav.masked[0]                               # straight ahead is blocked
    at_goal = Pose2D(5.8, 0.1, 1.0)
    assert nav.compute(at_goal, 0.5, 1.0).status == REACHED
    stopped = nav.compute(Pose2D(0.0, 0.0, 0.0), 0.0, 2.0)
    assert (stopped.linear, stopped.angular, stopped.status) == (0.0, 0.0, REACHED)
    nav.set_goal(0.0, 5.0, 3.0)                        # a new goal replaces the old one
    assert nav.compute(pose, 0.0, 3.0).status == DRIVING


def test_boxed_in_robot_turns_in_place_and_never_drives():
    world = ObstacleMap([Circle(math.cos(a) * 0.9, math.sin(a) * 0.9, 0.25)
                         for a in np.linspace(0, 2 * math.pi, 12, endpoint=False)])
    nav = VfhPlus()
    pose = Pose2D(0.0, 0.0, 0.3)
    nav.set_goal(5.0, 0.0, 0.0)
    for k in range(5):
        nav.add_scan(pose, ANGLES, scan(world, pose), 0.05, 10.0)
        cmd = nav.compute(pose, 0.0, 0.1 * k)
        assert cmd.status == BLOCKED and cmd.linear == 0.0 and cmd.angular != 0.0


def test_wall_just_ahead_forbids_forward_motion():
    world = ObstacleMap(polygons=[wall(0.55, -3.0, 0.55, 3.0, 0.1)])
    nav = VfhPlus()
    pose = Pose2D(0.0, 0.0, 0.0)
    nav.set_goal(5.0, 0.0, 0.0)
    nav.add_scan(pose, ANGLES, scan(world, pose), 0.05, 10.0)
    cmd = nav.compute(pose, 0.5, 0.0)
    assert cmd.linear == 0.0


def test_stuck_detection_fires_without_progress():
    p = VfhParams(stuck_timeout=5.0, stuck_progress=0.5)
    nav = VfhPlus(p)
    pose = Pose2D(0.0, 0.0, 0.0)
    nav.set_goal(10.0, 0.0, 0.0)
    statuses = [nav.compute(pose, 0.0, t).status for t in np.arange(0.0, 5.0, 0.5)]
    assert STUCK not in statuses
    cmd = nav.compute(pose, 0.0, 5.6)
    assert (cmd.status, cmd.linear, cmd.angular) == (STUCK, 0.0, 0.0)
    # progress resets the timer
    nav.set_goal(100.0, 0.0, 10.0)
    for t in np.arange(10.0, 30.0, 1.0):
        cmd = nav.compute(Pose2D(t - 10.0, 0.0, 0.0), 0.0, t)
    assert cmd.status == DRIVING


def test_refreshed_goal_keeps_the_stuck_clock():
    nav = VfhPlus(VfhParams(stuck_timeout=5.0))
    pose = Pose2D(0.0, 0.0, 0.0)
    nav.set_goal(10.0, 0.0, 0.0)
    for t in np.arange(0.0, 5.0, 0.5):
        nav.set_goal(10.0 + 0.1 * t, 0.0, t)          # a planner re-sending a drifting goal
        assert nav.compute(pose, 0.0, t).status == DRIVING
    nav.set_goal(10.6, 0.0, 5.5)
    assert nav.compute(pose, 0.0, 5.6).status == STUCK
    nav.set_goal(10.7, 0.0, 6.0)                      # the same goal again: still stuck
    assert nav.compute(pose, 0.0, 6.1).status == STUCK
    nav.set_goal(0.0, 10.0, 7.0)                      # a different goal: afresh
    assert nav.compute(pose, 0.0, 7.1).status == DRIVING


def test_reached_then_refreshed_goal_out_of_tolerance_drives_again():
    nav = VfhPlus()
    nav.set_goal(1.0, 0.0, 0.0)
    assert nav.compute(Pose2D(0.9, 0.0, 0.0), 0.0, 0.0).status == REACHED
    nav.set_goal(1.8, 0.0, 1.0)
    nav.add_scan(Pose2D(0.9, 0.0, 0.0), ANGLES, np.full(360, math.inf), 0.05, 10.0)
    cmd = nav.compute(Pose2D(0.9, 0.0, 0.0), 0.0, 1.1)
    assert cmd.status == DRIVING and cmd.linear > 0.0


finite = st.floats(allow_nan=True, allow_infinity=True, width=32)


@settings(max_examples=80, deadline=None)
@given(st.lists(finite, min_size=1, max_size=72), finite, finite, finite,
       st.floats(-2.0, 2.0))
def test_any_input_gives_finite_justified_commands(beams, x, y, yaw, speed):
    # up to 72 drawn ranges repeated around the 360 beams: a full 360-float list per example
    # overran Hypothesis' input buffer often enough to fail its filter health check
    nav = VfhPlus()
    nav.set_goal(3.0, 4.0, 0.0)
    pose = Pose2D(x, y, yaw)
    nav.add_scan(pose, ANGLES, np.resize(np.asarray(beams, dtype=float), 360), 0.05, 30.0)
    cmd = nav.compute(pose, speed, 1.0)
    assert math.isfinite(cmd.linear) and math.isfinite(cmd.angular)
    p = nav.params
    assert 0.0 <= cmd.linear <= p.max_speed and abs(cmd.angular) <= p.max_turn_rate
    if not pose.is_finite() or max(abs(x), abs(y)) >= 1e6:
        assert (cmd.linear, cmd.angular) == (0.0, 0.0)
