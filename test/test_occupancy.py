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


"""Tests of core/occupancy.py: path lengths around walls and line of sight on a grid."""

import math

import numpy as np
import pytest
from region_tracking.core.grid import Grid
from region_tracking.core.occupancy import FreeSpace, OccupancyMap


def _wall_world():
    grid = Grid(0.0, 0.0, 50.0, 50.0, 1.0)
    occupied = np.zeros(grid.shape, dtype=bool)
    occupied[:40, 25] = True          # a wall at x = 25..26 m from y = 0 to 40 m
    return grid, occupied


def test_empty_map_path_length_is_close_to_the_straight_line():
    grid = Grid(0.0, 0.0, 50.0, 50.0, 1.0)
    space = FreeSpace(grid, np.zeros(grid.shape, dtype=bool))
    distance = space.geodesic_distance(10.5, 10.5)
    xs, ys = np.meshgrid(grid.xs(), grid.ys())
    straight = np.hypot(xs - 10.5, ys - 10.5)
    assert np.all(distance >= straight - 1e-9)
    assert np.all(distance <= 1.03 * straight + 1e-9)


def test_path_goes_around_a_wall():
    grid, occupied = _wall_world()
    distance = FreeSpace(grid, occupied).geodesic_distance(10.5, 10.5)
    row, col = grid.cell_of(40.5, 10.5)
    around = 2 * math.hypot(15.0, 30.0)        # via the wall's end at (25.5, 40)
    assert around <= distance[row, col] <= 1.05 * around
    assert math.isinf(distance[5, 25])


def test_unreachable_cells_are_infinite_and_a_blocked_start_moves_to_free_space():
    grid = Grid(0.0, 0.0, 20.0, 20.0, 1.0)
    occupied = np.zeros(grid.shape, dtype=bool)
    occupied[5:15, 5] = occupied[5:15, 14] = occupied[5, 5:15] = occupied[14, 5:15] = True
    space = FreeSpace(grid, occupied)
    distance = space.geodesic_distance(1.5, 1.5)
    assert math.isinf(distance[10, 10])             # inside the closed box
    assert math.isfinite(distance[18, 18])
    inside_wall = space.geodesic_distance(5.5, 10.5)  # start on the wall: nearest free cell
    assert math.isfinite(inside_wall[10, 2])


def test_no_squeezing_between_diagonal_corners():
    grid = Grid(0.0, 0.0, 3.0, 3.0, 1.0)
    occupied = np.array([[False, True, False],
                         [True, False, True],
                         [False, True, False]])
    distance = FreeSpace(grid, occupied).geodesic_distance(0.5, 0.5)
    assert math.isinf(distance[1, 1]) and math.isinf(distance[2, 2])


def test_line_of_sight_is_cut_by_walls_and_range():
    grid, occupied = _wall_world()
    space = FreeSpace(grid, occupied)
    seen = space.visible(20.5, 10.5, 8.0)
    assert seen[grid.cell_of(23.5, 10.5)]
    assert not seen[grid.cell_of(28.5, 10.5)]      # behind the wall
    assert not seen[grid.cell_of(20.5, 19.5)]      # out of range
    assert not seen[occupied].any()
    open_space = FreeSpace(grid, np.zeros(grid.shape, dtype=bool)).visible(10.5, 10.5, 8.0)
    assert open_space.sum() == pytest.approx(math.pi * 64, rel=0.1)


def test_map_from_occupancy_values_and_resampling_keeps_thin_walls():
    fine = Grid(0.0, 0.0, 10.0, 10.0, 0.25)
    values = np.zeros(fine.shape, dtype=int)
    values[:, 21] = 100                         # a 0.25 m wall at x = 5.25..5.5
    values[0, 0] = -1
    occupancy = OccupancyMap.from_values(fine, values.ravel())
    assert occupancy.occupied.sum() == fine.ny
    coarse = occupancy.on_grid(Grid(0.0, 0.0, 10.0, 10.0, 1.0))
    assert coarse[:, 5].all() and not coarse[:, 3].any()
    assert occupancy.occupied_at(np.array([[5.3, 3.0], [2.0, 2.0], [-5.0, 0.0]])).tolist() \
        == [True, False, False]
    with pytest.raises(ValueError):
        OccupancyMap(fine, np.zeros((3, 3), dtype=bool))


def test_line_of_sight_density_is_the_disc_density_in_open_space_and_cut_by_walls():
    from region_tracking.core.density import density, Region
    grid, occupied = _wall_world()
    region = Region('binary', 8.0, 4.0)
    points = np.array([[20.5, 10.5], [40.5, 45.5]])
    open_space = FreeSpace(grid, np.zeros(grid.shape, dtype=bool))
    expected = density(grid, points, region)
    got = open_space.line_of_sight_density(points, region, 8.0)
    assert np.abs(got - expected).sum() <= 0.05 * expected.sum()
    walled = FreeSpace(grid, occupied).line_of_sight_density(points, region, 8.0)
    assert walled[grid.cell_of(28.5, 10.5)] == 0.0 and walled[grid.cell_of(23.5, 10.5)] == 1.0
    gaussian = FreeSpace(grid, occupied).line_of_sight_density(points, Region('gaussian'), 20.0)
    assert gaussian[grid.cell_of(20.5, 10.5)] == pytest.approx(Region('gaussian').peak())


def test_sim_obstacles_rasterise_onto_the_planner_grid():
    from region_tracking.sim.obstacles import ObstacleMap, rectangle, wall
    grid = Grid(0.0, 0.0, 30.0, 20.0, 1.0)
    obstacles = ObstacleMap(circles=[(5.0, 5.0, 1.0)],
                            polygons=[rectangle(10.0, 10.0, 14.0, 12.0),
                                      wall(20.0, 0.0, 20.0, 15.0, thickness=0.1)])
    occupied = obstacles.occupancy(grid.bounds, grid.resolution)
    assert occupied.shape == grid.shape
    assert occupied[grid.cell_of(5.0, 5.0)] and occupied[grid.cell_of(12.0, 11.0)]
    assert occupied[grid.cell_of(20.0, 7.0)]                    # the 0.1 m wall survives
    assert not occupied[grid.cell_of(25.0, 5.0)] and not occupied[grid.cell_of(2.0, 18.0)]
    around = FreeSpace(grid, occupied).geodesic_distance(15.5, 5.5)
    assert around[grid.cell_of(25.5, 5.5)] > 2 * 9.0             # around the wall's end
    assert not ObstacleMap().occupancy(grid.bounds, 1.0).any()


def test_planner_with_a_map_plans_around_walls_and_never_into_them():
    from region_tracking.core.geometry import Pose2D
    from region_tracking.core.planner import PlannerConfig, RegionPlanner
    from region_tracking.core.team import TeamState
    grid, occupied = _wall_world()
    config = PlannerConfig(bounds=(0.0, 0.0, 50.0, 50.0), line_of_sight=True)
    planner = RegionPlanner(config)
    team = TeamState(config.peer_timeout, config.merge_radius, config.comm_range,
                     bounds=config.bounds)
    team.update_pose('robot1', Pose2D(20.5, 10.5, 0.0), None, 0.0)
    # two targets at the same straight-line distance: one behind the wall, one in the open
    team.update_targets('robot1', np.array([[30.5, 10.5], [10.5, 10.5]]), 0.0)
    open_goal = planner.plan('robot1', team, 0.0).goal
    planner.set_map(OccupancyMap(grid, occupied))
    plan = planner.plan('robot1', team, 0.0)
    assert math.hypot(plan.goal.x - 10.5, plan.goal.y - 10.5) < 3.0   # the reachable one
    assert not occupied[grid.cell_of(plan.goal.x, plan.goal.y)]
    assert plan.utility[occupied].max() == 0.0
    assert math.isfinite(open_goal.x)
    # a goal that would fall in a wall moves to free space
    inside = planner.goal_pose(Pose2D(20.5, 10.5, 0.0), (25.5, 5.5))
    assert not occupied[grid.cell_of(inside.x, inside.y)]
    planner.set_map(None)
    assert planner.free_space is None
    planner.set_map(OccupancyMap(grid, np.zeros(grid.shape, dtype=bool)))
    assert planner.free_space is None           # nothing to plan around: the paper's planner
