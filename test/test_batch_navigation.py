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


"""Tests of sim/batch_navigation.py: the VFH+ core drives batch robots around obstacles."""

import numpy as np
from region_tracking.core.geometry import Pose2D
from region_tracking.core.motion import drive_towards_many
from region_tracking.sim.batch_navigation import VfhFleet
from region_tracking.sim.obstacles import ObstacleMap, rectangle
from region_tracking.sim.world import World, WorldConfig


def _drive(world: World, goals: np.ndarray, seconds: float, fleet=None) -> None:
    for k in range(int(round(seconds / 0.1))):
        if fleet is not None:
            if k % 10 == 0:
                fleet.set_goals(goals)
            v, w = fleet.commands()
        else:
            v, w = drive_towards_many(world.robot_poses(), goals, 1.0, 1.0)
        world.command_all(v, w)
        world.step(0.1)


def _world() -> World:
    world = World(WorldConfig(), ObstacleMap(polygons=[rectangle(20.0, 12.0, 22.0, 28.0)]),
                  seed=1)
    world.add_robot('robot1', Pose2D(10.0, 20.0, 0.0))
    world.add_robot('robot2', Pose2D(10.0, 35.0, 0.0))
    return world


def test_vfh_fleet_drives_around_a_wall_where_go_to_goal_is_stopped():
    goals = np.array([[35.0, 20.0], [35.0, 35.0]])
    world = _world()
    fleet = VfhFleet(world)
    _drive(world, goals, 150.0, fleet)
    final = world.robot_poses()[:, :2]
    assert np.all(np.hypot(*(final - goals).T) < 1.0)
    assert fleet.navigators['robot1'].status == 'reached'

    blind = _world()
    _drive(blind, goals, 150.0)
    assert blind.robot_poses()[0, 0] < 20.0          # held at the wall by the bumper


def test_vfh_fleet_holds_its_command_within_a_control_period_and_stops_without_goal():
    world = _world()
    fleet = VfhFleet(world, control_period=0.5)
    v, w = fleet.commands()
    assert np.all(v == 0.0) and np.all(w == 0.0)     # no goal yet: no motion
    fleet.set_goals(np.array([[35.0, 20.0], [35.0, 35.0]]))
    world.step(0.6)
    first = fleet.commands()
    world.step(0.1)
    again = fleet.commands()
    assert np.array_equal(first[0], again[0]) and np.array_equal(first[1], again[1])
    assert np.all(first[0] > 0.0)


def test_a_cluttered_scenario_runs_with_vfh_the_map_and_an_occluding_sensor():
    from region_tracking.experiments.runner import run_once
    from region_tracking.experiments.scenario import load
    scenario = load('buildings', {'duration': 20.0, 'navigation': 'vfh', 'planner_map': True,
                                  'robots': 2, 'targets': 6})
    result = run_once(scenario, 'global_max', 16.0, scenario.seed)
    assert 0.0 <= result.observation <= 100.0 and result.plans == 2 * 20
    assert load('buildings').navigation == 'vfh' and load('buildings').planner_map
    open_world = load('buildings_open')
    assert open_world.navigation == 'direct' and not open_world.planner_map
    assert not open_world.obstacle_map().segments.size


def test_observation_of_an_occluding_sensor_is_cut_by_walls():
    from region_tracking.sim.sensors import observed_in_sight
    obstacles = ObstacleMap(polygons=[rectangle(20.0, 12.0, 22.0, 28.0)])
    robots = np.array([[18.0, 20.0]])
    targets = np.array([[24.0, 20.0], [18.0, 25.0], [40.0, 20.0]])
    assert observed_in_sight(robots, targets, 8.0, obstacles).tolist() == [False, True, False]


def test_a_scenario_with_obstacles_drives_vfh_unless_go_to_goal_is_named(tmp_path):
    import warnings

    import pytest
    from region_tracking.experiments.runner import run_once
    from region_tracking.experiments.scenario import dump, load, Scenario
    wall = {'rectangles': [[20.0, 5.0, 22.0, 45.0]]}
    small = {'robots': 2, 'targets': 4, 'duration': 15.0, 'comm_ranges': ['inf'],
             'strategies': ['global_max'], 'seed': 3}
    with warnings.catch_warnings():
        warnings.simplefilter('error')          # the default among obstacles does not warn
        cluttered = Scenario(obstacles=wall, **small)
        open_world = Scenario(**small)
    assert cluttered.navigation == 'vfh' and open_world.navigation == 'direct'
    with pytest.warns(UserWarning, match='rankings of strategies among obstacles are not '
                      'meaningful'):
        direct = Scenario(obstacles=wall, navigation='direct', **small)
    assert direct.navigation == 'direct'
    with warnings.catch_warnings():
        warnings.simplefilter('error')          # named vfh, or go-to-goal in the open: quiet
        Scenario(obstacles=wall, navigation='vfh', **small)
        Scenario(navigation='direct', **small)
    # what ran is written down: the dumped scenario says vfh
    dump(cluttered, str(tmp_path / 'cluttered.yaml'))
    assert load(str(tmp_path / 'cluttered.yaml')).navigation == 'vfh'
    # and the run is the VFH+ run, not the go-to-goal one (the robots' paths differ)
    paths = {}
    for label, scenario in (('auto', cluttered),
                            ('vfh', Scenario(obstacles=wall, navigation='vfh', **small)),
                            ('direct', direct)):
        trace = []
        run_once(scenario, 'global_max', float('inf'), 3, trace=trace)
        paths[label] = np.array([t['robots'] for t in trace])
    assert np.array_equal(paths['auto'], paths['vfh'])
    assert not np.allclose(paths['auto'], paths['direct'])
