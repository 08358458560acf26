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

"""The Observation metric (Eq. 1) and the go-to-goal unicycle controller."""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

from region_tracking.core.geometry import Pose2D
from region_tracking.core.metrics import (observation, ObservationMeter, observed_count,
                                          observed_mask)
from region_tracking.core.motion import drive_towards, drive_towards_many
from region_tracking.sim.world import World, WorldConfig


def test_observed_counts_each_target_once():
    robots = np.array([[0.0, 0.0], [1.0, 0.0]])
    targets = np.array([[0.5, 0.0], [8.0, 0.0], [9.5, 0.0], [20.0, 0.0]])
    assert observed_mask(robots, targets, 8.0).tolist() == [True, True, False, False]
    assert observed_count(robots, targets, 9.0) == 3
    assert observed_count(np.zeros((0, 2)), targets, 8.0) == 0
    assert observed_count(robots, np.zeros((0, 2)), 8.0) == 0


def test_meter_is_the_time_average_of_n_over_n_in_percent():
    meter = ObservationMeter(1.0)
    robots = np.array([[0.0, 0.0]])
    meter.update(robots, [[0.5, 0.0], [5.0, 0.0]], 1.0)   # 1/2 for 1 s
    meter.update(robots, [[0.5, 0.0], [0.2, 0.0]], 3.0)   # 2/2 for 3 s
    meter.update(robots, np.zeros((0, 2)), 10.0)          # no targets: not counted
    assert meter.value == pytest.approx(100.0 * (0.5 * 1 + 1.0 * 3) / 4)
    assert meter.elapsed == pytest.approx(4.0)
    assert observation([0.5, 1.0], [1.0, 3.0]) == pytest.approx(meter.value)
    assert observation([0.25, 0.75]) == pytest.approx(50.0)
    with pytest.raises(ValueError):
        ObservationMeter(0.0)


def test_controller_turns_in_place_then_drives():
    v, w = drive_towards(Pose2D(0.0, 0.0, 0.0), (0.0, -10.0), 1.0, 1.5)
    assert v == 0.0 and w == pytest.approx(-1.5)
    v, w = drive_towards(Pose2D(0.0, 0.0, 0.0), (10.0, 0.0), 1.0, 1.5)
    assert v == pytest.approx(1.0) and w == pytest.approx(0.0)
    v, w = drive_towards(Pose2D(0.0, 0.0, 0.0), (0.5, 0.0), 1.0, 1.5)
    assert v == pytest.approx(0.5)   # slowing down inside slow_radius
    assert drive_towards(Pose2D(0.0, 0.0, 0.0), (0.1, 0.0), 1.0, 1.5) == (0.0, 0.0)
    assert drive_towards(Pose2D(0.0, 0.0, 0.0), (math.nan, 0.0), 1.0, 1.5) == (0.0, 0.0)
    assert drive_towards(Pose2D(math.inf, 0.0, 0.0), (1.0, 0.0), 1.0, 1.5) == (0.0, 0.0)


@settings(max_examples=40, deadline=None)
@given(st.floats(2.0, 48.0), st.floats(2.0, 48.0), st.floats(-math.pi, math.pi),
       st.floats(2.0, 48.0), st.floats(2.0, 48.0))
def test_controller_reaches_any_goal_in_the_world(x, y, yaw, gx, gy):
    world = World(WorldConfig(), seed=0)
    world.add_robot('r', Pose2D(x, y, yaw))
    for _ in range(1200):
        pose = world.robot_pose('r')
        v, w = drive_towards(pose, (gx, gy), 1.0, 1.5)
        assert abs(v) <= 1.0 and abs(w) <= 1.5
        world.command('r', v, w)
        world.step(0.1)
    pose = world.robot_pose('r')
    assert math.hypot(pose.x - gx, pose.y - gy) < 0.3


def test_vectorised_matches_scalar():
    poses = np.array([[0.0, 0.0, 0.0], [5.0, 5.0, 2.0], [1.0, 1.0, -1.0]])
    goals = np.array([[3.0, 4.0], [5.0, 5.05], [-2.0, 3.0]])
    v, w = drive_towards_many(poses, goals, 1.0, 1.5)
    for i in range(3):
        assert (v[i], w[i]) == pytest.approx(drive_towards(Pose2D(*poses[i]), goals[i],
                                                           1.0, 1.5))
