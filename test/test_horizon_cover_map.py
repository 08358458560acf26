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


"""Horizon Cover (and Region Plus's re-enactment) on a known map: path lengths, not lines."""

import math

import numpy as np
from region_tracking.core.coverage import coverage, HorizonConfig, plan_team
from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import Grid
from region_tracking.core.occupancy import FreeSpace, OccupancyMap, PathTravel
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.team import TeamState

BOUNDS = (0.0, 0.0, 50.0, 50.0)


def _wall_world():
    grid = Grid(0.0, 0.0, 50.0, 50.0, 1.0)
    occupied = np.zeros(grid.shape, dtype=bool)
    occupied[:40, 25] = True          # a wall at x = 25..26 m from y = 0 to 40 m
    return grid, occupied


def _team(robots: dict, targets: dict, now: float) -> TeamState:
    team = TeamState(3.0, 1.0, -1.0)
    for name, (x, y) in robots.items():
        team.update_pose(name, Pose2D(x, y, 0.0), None, now)
        team.update_targets(name, np.asarray(targets.get(name, np.zeros((0, 2))),
                                             dtype=float).reshape(-1, 2), now)
    return team


def test_path_travel_distances_are_the_geodesic_ones_and_walls_are_unreachable():
    grid, occupied = _wall_world()
    space = FreeSpace(grid, occupied)
    travel = PathTravel(space, np.array([[20.5, 10.5]]))
    points = np.array([[30.5, 10.5], [25.5, 10.5], [20.5, 10.5], [20.5, 20.5]])
    distance = travel.distance(points)[0]
    geodesic = space.geodesic_distance(20.5, 10.5)
    assert math.isclose(distance[0], geodesic[10, 30])
    assert distance[0] > 2 * math.hypot(5.0, 29.5) - 1e-9     # around the wall's end
    assert math.isinf(distance[1])                           # in the wall
    assert distance[2] == 0.0                                # staying
    assert math.isclose(distance[3], 10.0)


def test_path_travel_computes_a_robots_paths_only_when_asked_and_rows_pick_robots():
    grid, occupied = _wall_world()
    space = FreeSpace(grid, occupied)
    robots = np.array([[20.5, 10.5], [40.5, 30.5], [10.5, 40.5]])
    travel = PathTravel(space, robots)
    points = np.array([[30.5, 10.5], [25.5, 40.5], [20.5, 10.5]])
    reach = np.array([[1.0, 4.0, 9.0]])
    part = travel.positions(points, reach, np.array([2]))
    assert [tree is None for tree in travel._trees] == [True, True, False]
    whole = PathTravel(space, robots)
    assert np.array_equal(part[0], whole.positions(points, np.repeat(reach, 3, 0))[2])
    assert np.array_equal(travel.distance(points, np.array([2, 0])),
                          whole.distance(points)[[2, 0]])


def test_fixed_robots_are_scored_at_their_goal_only_and_the_plan_is_unchanged():
    # a robot held at its goal (inactive) gets the same plan for the others whether or not
    # its coverage of every other candidate is computed (plan_team computes only its goal)
    config = HorizonConfig(cover_radius=7.5, horizon=6.0, lead_times=(0.0, 3.0, 6.0))
    robots = np.array([[10.0, 10.0], [14.0, 10.0], [40.0, 40.0]])
    targets = np.array([[12.0, 11.0], [30.0, 35.0], [45.0, 44.0]])
    v = np.array([[0.5, 0.0], [0.0, -0.5], [0.0, 0.0]])
    previous = np.array([[np.nan, np.nan], [np.nan, np.nan], [40.5, 40.0]])
    held = np.array([True, True, False])
    goals, _ = plan_team(robots, np.ones(3), targets, v, (0.0, 0.0, 50.0, 50.0), config,
                         previous, active=held)
    assert np.array_equal(goals[2], previous[2])
    # the robot held next to the third target covers it: nobody else drives there
    assert all(np.hypot(*(g - targets[2])) > 7.5 for g in goals[:2])


def test_positions_on_the_way_follow_the_path_around_the_wall():
    grid, occupied = _wall_world()
    space = FreeSpace(grid, occupied)
    start = np.array([[20.5, 10.5]])
    travel = PathTravel(space, start)
    goal = np.array([[30.5, 10.5]])
    total = travel.distance(goal)[0, 0]
    reach = np.linspace(0.0, total + 5.0, 60)[None, :]
    pos = travel.positions(goal, reach)[0, 0]                 # (H, 2)
    assert np.allclose(pos[0], start[0])
    assert np.allclose(pos[-1], goal[0])                      # arrived, stays there
    assert not OccupancyMap(grid, occupied).occupied_at(pos).any()
    assert pos[:, 1].max() >= 40.0                            # went round the wall's end
    # driving a length l puts the robot at most l (straight) from the start, and further
    # along the path never closer to the goal by path length than the length left
    assert np.all(np.hypot(*(pos - start[0]).T) <= reach[0] + 1e-6)
    # a point no path reaches: the robot stays
    boxed = occupied.copy()
    boxed[44:49, 44] = boxed[44:49, 48] = boxed[44, 44:49] = boxed[48, 44:49] = True
    travel = PathTravel(FreeSpace(grid, boxed), start)
    inside = np.array([[46.5, 46.5]])
    assert math.isinf(travel.distance(inside)[0, 0])
    assert np.allclose(travel.positions(inside, reach)[0, 0], start[0])


def test_a_robot_behind_a_wall_takes_the_target_a_short_path_reaches():
    # target A is 10 m away in a straight line but behind the wall (about 60 m by path);
    # target B is 14 m away in the open: straight-line planning goes for A, the map for B
    grid, occupied = _wall_world()
    robot = np.array([[20.5, 10.5]])
    targets = np.array([[30.5, 10.5], [6.5, 10.5]])
    config = HorizonConfig(cover_radius=7.5, horizon=10.0, lead_times=(0.0, 5.0, 10.0),
                           grid_step=5.0)
    speeds = np.array([1.0])
    straight, _ = plan_team(robot, speeds, targets, np.zeros((2, 2)), BOUNDS, config)
    travel = PathTravel(FreeSpace(grid, occupied), robot, line_of_sight=True)
    mapped, _ = plan_team(robot, speeds, targets, np.zeros((2, 2)), BOUNDS, config,
                          travel=travel)
    assert straight[0, 0] > 20.5                    # towards A, through the wall
    assert mapped[0, 0] < 20.5                      # towards B, the side it can reach
    assert np.hypot(*(mapped[0] - targets[1])) < np.hypot(*(mapped[0] - targets[0]))


def test_no_horizon_cover_goal_inside_a_building():
    grid = Grid(0.0, 0.0, 50.0, 50.0, 1.0)
    occupied = np.zeros(grid.shape, dtype=bool)
    occupied[10:30, 10:30] = True                   # a 20 x 20 m building in the middle
    planner = RegionPlanner(PlannerConfig(strategy='horizon_cover', bounds=BOUNDS))
    planner.set_map(OccupancyMap(grid, occupied))
    assert planner.free_space is not None
    robots = {'r1': (5.5, 5.5), 'r2': (40.5, 40.5), 'r3': (5.5, 40.5)}
    # targets just inside and around the building: candidates (predictions, midpoints,
    # the lattice) fall in it, and none may be chosen
    targets = {'r1': [[9.0, 9.0], [12.0, 6.0]], 'r2': [[31.0, 31.0], [35.0, 28.0]],
               'r3': [[8.0, 33.0]]}
    occupancy = OccupancyMap(grid, occupied)
    for step in range(6):
        now = float(step)
        team = _team(robots, targets, now)
        for name in robots:
            goal = planner.plan(name, team, now).goal
            assert not occupancy.occupied_at(np.array([[goal.x, goal.y]]))[0], (name, goal)
            distance = planner.free_space.geodesic_distance(*robots[name])
            assert math.isfinite(distance[grid.cell_of(goal.x, goal.y)])


def _plans(planner: RegionPlanner, steps: int = 6) -> list:
    rng = np.random.default_rng(3)
    targets = rng.uniform(2.0, 48.0, (8, 2))
    velocity = rng.normal(0.0, 0.4, (8, 2))
    robots = {'r1': np.array([5.0, 5.0]), 'r2': np.array([25.0, 30.0]),
              'r3': np.array([45.0, 12.0])}
    out = []
    for step in range(steps):
        now = float(step)
        xy = np.clip(targets + velocity * now, 0.0, 50.0)
        seen = {n: xy[np.hypot(*(xy - p).T) <= 12.0] for n, p in robots.items()}
        team = _team({n: tuple(p) for n, p in robots.items()}, seen, now)
        for name in robots:
            goal = planner.plan(name, team, now).goal
            out.append((goal.x, goal.y, goal.yaw))
            robots[name] = robots[name] + 0.5 * (np.array([goal.x, goal.y]) - robots[name])
    return out


def test_without_a_map_or_with_an_empty_one_the_plans_do_not_change():
    grid = Grid(0.0, 0.0, 50.0, 50.0, 1.0)
    for strategy in ('horizon_cover', 'region_plus'):
        config = PlannerConfig(strategy=strategy, bounds=BOUNDS, comm_range=30.0)
        plain = _plans(RegionPlanner(config))
        empty = RegionPlanner(config)
        empty.set_map(OccupancyMap(grid, np.zeros(grid.shape, dtype=bool)))
        assert empty.free_space is None
        assert _plans(empty) == plain             # bit for bit


def test_horizon_cover_without_a_map_matches_the_straight_line_plan_exactly():
    # golden values from the straight-line team planner before the map was added to it
    robots = np.array([[5.0, 5.0], [30.0, 20.0], [44.0, 40.0]])
    targets = np.array([[10.0, 12.0], [14.0, 8.0], [33.0, 26.0], [40.0, 44.0], [25.0, 45.0]])
    velocity = np.array([[0.3, 0.0], [0.0, -0.2], [0.1, 0.1], [-0.4, 0.0], [0.0, 0.5]])
    config = HorizonConfig(cover_radius=7.5, horizon=10.0, lead_times=(0.0, 5.0, 10.0),
                           grid_step=5.0)
    goals, scores = plan_team(robots, np.ones(3), targets, velocity, BOUNDS, config)
    assert goals.tolist() == GOLDEN_GOALS
    assert scores.tolist() == GOLDEN_SCORES


def test_region_plus_re_enacts_teammates_with_path_lengths():
    grid, occupied = _wall_world()
    config = PlannerConfig(strategy='region_plus', bounds=BOUNDS)
    planner = RegionPlanner(config)
    planner.set_map(OccupancyMap(grid, occupied))
    robots = {'r1': (20.5, 10.5), 'r2': (5.5, 45.5)}
    targets = {'r1': [[30.5, 10.5]], 'r2': [[10.5, 45.5]]}
    team = _team(robots, targets, 0.0)
    occupancy = OccupancyMap(grid, occupied)
    for name in robots:
        goal = planner.plan(name, team, 0.0).goal
        assert not occupancy.occupied_at(np.array([[goal.x, goal.y]]))[0]


#: plan_team's answer for the case above at the commit before the map (995052a)
GOLDEN_GOALS = [[30.0, 20.0], [44.0, 40.0], [40.0, 44.0]]
GOLDEN_SCORES = [21.647576156400003, 21.647576156400007, 21.647576156400007]


def test_with_line_of_sight_a_target_behind_the_wall_is_not_covered():
    grid, occupied = _wall_world()
    space = FreeSpace(grid, occupied)
    robot = np.array([[22.5, 10.5]])
    behind, open_side = np.array([27.5, 10.5]), np.array([16.5, 10.5])   # both 5-6 m away
    pred = np.array([[behind, open_side]])                              # (H = 1, N = 2, 2)
    times, speeds = np.array([1.0]), np.array([1.0])
    cand = robot.copy()                                                  # stay
    blind = coverage(robot, speeds, cand, pred, times, 7.5, PathTravel(space, robot))
    seeing = coverage(robot, speeds, cand, pred, times, 7.5,
                      PathTravel(space, robot, line_of_sight=True))
    assert blind[0, 0, 0].tolist() == [True, True]
    assert seeing[0, 0, 0].tolist() == [False, True]
    assert space.clear(robot, open_side[None]).tolist() == [True]
    assert space.clear(robot, behind[None]).tolist() == [False]
