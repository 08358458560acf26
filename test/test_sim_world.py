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

"""The world model: robots, targets, motion models, watchdog, determinism (no DDS)."""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

from region_tracking.core.geometry import Pose2D
from region_tracking.sim.obstacles import ObstacleMap
from region_tracking.sim.world import TARGET_MODELS, World, WorldConfig


def make_world(model='random', seed=3, targets=12, **kw):
    world = World(WorldConfig(target_model=model, **kw), seed=seed)
    world.add_targets(targets)
    return world


@pytest.mark.parametrize('model', TARGET_MODELS)
def test_targets_stay_inside_and_move_at_their_speed(model):
    world = make_world(model)
    r = world.config.target_radius
    prev = world.targets_xy()
    for _ in range(3000):
        world.step(0.1)
        xy = world.targets_xy()
        assert np.all(xy >= r - 1e-9) and np.all(xy <= 50.0 - r + 1e-9)
        step = np.hypot(*(xy - prev).T)
        # members of a group may hurry to their slot at 1.5x the walking speed
        assert np.all(step <= 1.5 * 0.5 * 0.1 + 1e-9)
        prev = xy
    assert np.all(np.isfinite(world.targets_xy()))


def test_random_model_keeps_constant_speed_and_reflects():
    world = World(WorldConfig(heading_change_rate=0.0), seed=1)
    tid = world.add_target([49.0, 25.0])
    world.targets.heading[0] = 0.0  # heading east, into the wall
    for _ in range(40):
        world.step(0.1)
    (x, y), = world.targets_xy()
    assert world.target_ids.tolist() == [tid]
    # 2 m of travel: 0.75 m to the wall (radius 0.25) then 1.25 m back west
    assert x == pytest.approx(49.75 - 1.25, abs=1e-6)
    assert y == pytest.approx(25.0)
    assert abs(abs(world.target_headings()[0]) - math.pi) < 1e-9


def test_same_seed_same_world_and_targets_independent_of_robots():
    a, b = make_world(seed=9), make_world(seed=9)
    a.add_robot('r1', Pose2D(5.0, 5.0, 0.0))
    b.add_robot('r1', Pose2D(5.0, 5.0, 0.0))
    c = make_world(seed=9)  # no robot at all
    for k in range(500):
        a.command('r1', 1.0, 0.3)
        b.command('r1', 1.0, 0.3)
        for w in (a, b, c):
            w.step(0.1)
    assert np.array_equal(a.targets_xy(), b.targets_xy())
    assert np.array_equal(a.robot_poses(), b.robot_poses())
    assert np.array_equal(a.targets_xy(), c.targets_xy())
    assert not np.array_equal(a.targets_xy(), make_world(seed=10).targets_xy())


def test_unicycle_limits_and_watchdog():
    world = World(WorldConfig(robot_max_accel=100.0, cmd_timeout=0.5), seed=0)
    world.add_robot('r', Pose2D(10.0, 10.0, 0.0))
    assert world.command('r', 5.0, 0.0)  # saturated to 1 m/s
    world.step(0.1)
    assert world.robot_velocity('r')[0] == pytest.approx(1.0)
    assert world.robot_pose('r').x == pytest.approx(10.1)
    for _ in range(5):
        world.step(0.1)
    assert world.robot_velocity('r')[0] == pytest.approx(1.0)  # 0.5 s old: still fresh
    world.step(0.1)
    world.step(0.1)
    assert world.robot_velocity('r') == (0.0, 0.0)  # stale: the watchdog stopped it
    x = world.robot_pose('r').x
    world.step(0.1)
    assert world.robot_pose('r').x == x
    assert not world.command('r', math.nan, 0.0)
    assert not world.command('nobody', 1.0, 0.0)


def test_turn_rate_and_acceleration_limits():
    world = World(WorldConfig(robot_max_accel=1.0, robot_max_turn_rate=1.0), seed=0)
    world.add_robot('r', Pose2D(25.0, 25.0, 0.0))
    world.command('r', 1.0, 3.0)
    world.step(0.1)
    v, w = world.robot_velocity('r')
    assert v == pytest.approx(0.1) and w == pytest.approx(1.0)
    assert world.robot_acceleration('r')[0] == pytest.approx(1.0)
    assert world.robot_pose('r').yaw == pytest.approx(0.1)


def test_robot_cannot_enter_obstacles_or_leave_the_world():
    obstacles = ObstacleMap([[20.0, 10.0, 1.0]])
    world = World(WorldConfig(robot_max_accel=100.0), obstacles, seed=0)
    world.add_robot('a', Pose2D(15.0, 10.0, 0.0))
    world.add_robot('b', Pose2D(47.0, 30.0, 0.0))
    for _ in range(100):
        world.command('a', 1.0, 0.0)
        world.command('b', 1.0, 0.0)
        world.step(0.1)
    assert world.robot_pose('a').x < 20.0 - 1.0 - 0.35 + 1e-6
    assert world.robot_pose('a').x > 18.0
    assert world.robot_pose('b').x <= 50.0 - 0.35
    assert world.robot_velocity('a')[0] == 0.0
    with pytest.raises(ValueError):
        world.add_robot('c', Pose2D(20.0, 10.0, 0.0))


def test_add_and_remove_at_run_time():
    world = make_world(targets=3)
    world.add_robot('r1')
    world.add_robot('r2', Pose2D(1.0, 1.0, 0.0))
    with pytest.raises(ValueError):
        world.add_robot('r1')
    world.step(0.1)
    assert world.robot_names == ['r1', 'r2']
    assert world.remove_robot('r1') and not world.remove_robot('r1')
    assert world.robot_names == ['r2'] and world.robot_poses().shape == (1, 3)
    ids = world.target_ids.tolist()
    new = world.add_target([10.0, 10.0])
    assert new not in ids and len(world.target_ids) == 4
    assert world.remove_target(ids[0]) and not world.remove_target(ids[0])
    assert world.target_ids.tolist() == ids[1:] + [new]
    world.step(0.1)
    with pytest.raises(ValueError):
        world.add_target([60.0, 10.0])


def test_groups_split_and_merge():
    world = make_world('groups', targets=12, group_split_rate=0.05, group_merge_radius=3.0)
    splits = merges = 0
    before = len(set(world.group_of().tolist()))
    assert before == 4  # 12 targets in groups of 3
    for _ in range(6000):
        world.step(0.1)
        now = len(set(world.group_of().tolist()))
        splits += now > before
        merges += now < before
        before = now
    assert splits >= 3 and merges >= 3, (splits, merges)


def test_observed_count_matches_eq1_definition():
    world = World(WorldConfig(), seed=0)
    world.add_robot('a', Pose2D(10.0, 10.0, 0.0))
    world.add_robot('b', Pose2D(14.0, 10.0, 0.0))
    for xy in ([12.0, 10.0], [18.0, 10.0], [30.0, 30.0], [10.0, 18.0]):
        world.add_target(xy)
    # (12,10) is seen by both but counts once; (18,10) by b; (10,18) at exactly 8 m by a
    assert world.observed_count(8.0) == 3


@settings(max_examples=30, deadline=None)
@given(st.floats(-5.0, 5.0), st.floats(-5.0, 5.0), st.integers(0, 2 ** 16))
def test_any_command_keeps_robot_finite_and_inside(v, w, seed):
    world = World(WorldConfig(), seed=seed)
    world.add_robot('r')
    for _ in range(50):
        world.command('r', v, w)
        world.step(0.2)
    pose = world.robot_pose('r')
    assert pose.is_finite()
    assert 0.35 - 1e-9 <= pose.x <= 50.0 - 0.35 + 1e-9
    assert -math.pi <= pose.yaw < math.pi
