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

"""The tracker adapter's core: pose history (interpolation) and detections to map targets."""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

from region_tracking.core import pose_history as ph
from region_tracking.core.detections import (detections_to_targets, select_targets,
                                             TargetSet, to_map, valid_bounds)
from region_tracking.core.geometry import Pose2D, to_local
from region_tracking.core.pose_history import PoseHistory

BOUNDS = (0.0, 0.0, 50.0, 50.0)


def test_target_ahead_of_robot_facing_north():
    # the worked example: robot at (10, 0) facing north, target 5 m ahead
    robot = Pose2D(10.0, 0.0, math.pi / 2)
    result = detections_to_targets([[5.0, 0.0, 0.0]], robot, BOUNDS, 10)
    assert result.targets[:, :2] == pytest.approx(np.array([[10.0, 5.0]]))
    assert result.targets[0, 2] == pytest.approx(math.pi / 2)
    assert result.dropped == 0


def test_sensor_offset_applies_before_robot_pose():
    robot = Pose2D(10.0, 0.0, math.pi / 2)
    # sensor 0.5 m ahead of base_link, looking backwards: a target 2 m ahead of the sensor
    # is 1.5 m behind the robot
    offset = Pose2D(0.5, 0.0, math.pi)
    points = to_map([[2.0, 0.0, math.nan]], robot, offset)
    assert points[0, :2] == pytest.approx([10.0, -1.5])


def test_map_frame_detections_pass_through():
    points = to_map([[3.0, 4.0, 0.2]], None)
    assert points.tolist() == [[3.0, 4.0, 0.2]]


def test_non_finite_and_out_of_bounds_dropped_and_cap():
    targets = [[1.0, 1.0, 0.0], [math.nan, 2.0, 0.0], [60.0, 1.0, 0.0], [2.0, math.inf, 0.0],
               [5.0, 5.0, math.nan], [49.0, 49.0, 0.0], [50.0, 50.0, 0.0]]
    result = select_targets(targets, BOUNDS, 2, reference=(0.0, 0.0))
    assert result.non_finite == 2 and result.out_of_bounds == 1 and result.over_cap == 2
    assert result.targets.tolist() == [[1.0, 1.0, 0.0], [5.0, 5.0, 0.0]]
    uncapped = select_targets(targets, BOUNDS, 10)
    assert uncapped.targets.shape == (4, 3)      # bounds are inclusive
    assert select_targets(np.zeros((0, 3)), BOUNDS, 5).targets.shape == (0, 3)
    assert select_targets(targets, BOUNDS, 0).targets.shape == (0, 3)


def test_valid_bounds():
    assert valid_bounds([0, 0, 50, 50])
    assert not valid_bounds([0, 0, 0, 50])
    assert not valid_bounds([0, 0, math.nan, 50])
    assert not valid_bounds([0, 0, 50])


@settings(max_examples=100, deadline=None)
@given(st.floats(-100, 100), st.floats(-100, 100), st.floats(-math.pi, math.pi),
       st.lists(st.tuples(st.floats(-20, 20), st.floats(-20, 20)), max_size=8))
def test_transform_round_trips_with_to_local(x, y, yaw, local):
    robot = Pose2D(x, y, yaw)
    points = np.array([[a, b, 0.0] for a, b in local]).reshape(-1, 3)
    global_points = to_map(points, robot)
    assert to_local(robot, global_points[:, :2]) == pytest.approx(points[:, :2], abs=1e-9)
    kept = detections_to_targets(points, robot, (-200, -200, 200, 200), 3).targets
    assert kept.shape[0] == min(3, len(local))
    assert np.all(np.isfinite(kept))


def test_target_set_timeout_and_order():
    targets = TargetSet(timeout=1.0)
    assert targets.current(0.0).shape == (0, 3)
    assert targets.update(10.0, [[1.0, 2.0, 0.0]])
    assert targets.current(10.5).tolist() == [[1.0, 2.0, 0.0]]
    assert targets.current(11.5).shape == (0, 3)
    assert not targets.update(9.0, [[5.0, 5.0, 0.0]])       # an older set does not win
    assert targets.update(11.0, np.zeros((0, 3)))            # tracking nothing now
    assert targets.current(11.2).shape == (0, 3)


def test_pose_history_interpolates_position_and_shorter_arc():
    history = PoseHistory(duration=5.0)
    history.add(0.0, Pose2D(0.0, 0.0, math.pi - 0.1))
    history.add(1.0, Pose2D(2.0, 4.0, -math.pi + 0.1))
    pose = history.at(0.5)
    assert (pose.x, pose.y) == pytest.approx((1.0, 2.0))
    assert abs(abs(pose.yaw) - math.pi) < 1e-9        # through +-pi, not through 0
    assert history.at(0.25).yaw == pytest.approx(math.pi - 0.05)


def test_pose_history_window_and_reasons():
    history = PoseHistory(duration=2.0, max_extrapolation=0.2)
    assert history.lookup(0.0) == (None, ph.EMPTY)
    for k in range(50):
        history.add(0.1 * k, Pose2D(0.1 * k, 0.0, 0.0))
    assert len(history) <= 22
    assert history.lookup(1.0) == (None, ph.TOO_OLD)
    assert history.lookup(4.9 + 0.15)[1] == ph.OK
    assert history.lookup(4.9 + 0.15)[0].x == pytest.approx(4.9)
    assert history.lookup(5.5) == (None, ph.TOO_NEW)
    assert history.at(4.05).x == pytest.approx(4.05)
    assert history.at(math.nan) is None


def test_pose_history_out_of_order_and_bad_poses():
    history = PoseHistory(duration=10.0)
    history.add(2.0, Pose2D(2.0, 0.0))
    history.add(1.0, Pose2D(1.0, 0.0))
    history.add(1.0, Pose2D(1.5, 0.0))        # same stamp replaces
    assert not history.add(1.5, Pose2D(math.nan, 0.0))
    assert not history.add(math.inf, Pose2D(0.0, 0.0))
    assert len(history) == 2
    assert history.at(1.5).x == pytest.approx(1.75)
    assert history.latest[0] == 2.0
    with pytest.raises(ValueError):
        PoseHistory(duration=0.0)
