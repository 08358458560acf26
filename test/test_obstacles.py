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

"""The simulated world's static obstacles: distances, inflated footprints, the laser."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from region_tracking.sim.obstacles import (Circle, ObstacleMap, Polygon, random_circle_field,
                                           rectangle, wall)


def test_circle_distance_and_inside():
    world = ObstacleMap([Circle(2.0, 0.0, 0.5)])
    np.testing.assert_allclose(world.distance([[0.0, 0.0], [2.0, 0.0], [2.0, 1.5]]),
                               [1.5, -0.5, 1.0])
    assert world.inside([[1.2, 0.0]], inflation=0.4).tolist() == [True]
    assert world.inside([[1.0, 0.0]], inflation=0.4).tolist() == [False]


def test_polygon_signed_distance():
    world = ObstacleMap(polygons=[rectangle(0.0, 0.0, 2.0, 1.0)])
    d = world.distance([[1.0, 0.5], [3.0, 0.5], [1.0, 2.0], [-1.0, -1.0], [0.1, 0.5]])
    np.testing.assert_allclose(d, [-0.5, 1.0, 1.0, math.sqrt(2.0), -0.1], atol=1e-12)


def test_non_convex_polygon_inside():
    u_shape = Polygon(((0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)))
    world = ObstacleMap(polygons=[u_shape])
    inside = world.inside([[0.5, 2.0], [1.5, 2.0], [2.5, 2.0], [1.5, 0.5]])
    assert inside.tolist() == [True, False, True, True]
    assert world.distance([1.5, 2.0])[0] == pytest.approx(0.5)


def test_empty_map_is_infinitely_far_and_blind():
    world = ObstacleMap()
    assert world.distance([0.0, 0.0])[0] == math.inf
    assert np.all(np.isinf(world.raycast([0.0, 0.0], 0.0, np.linspace(-1, 1, 5), 10.0)))
    assert world.bounds() == (0.0, 0.0, 0.0, 0.0)


def test_raycast_circle_and_wall():
    world = ObstacleMap([Circle(5.0, 0.0, 1.0)], [wall(0.0, 3.0, 10.0, 3.0, thickness=0.2)])
    angles = np.array([0.0, math.pi / 2, math.pi, -math.pi / 2])
    ranges = world.raycast([0.0, 0.0], 0.0, angles, max_range=20.0)
    np.testing.assert_allclose(ranges[:2], [4.0, 2.9], atol=1e-9)
    assert np.isinf(ranges[2]) and np.isinf(ranges[3])
    # the heading rotates the beams; max_range clips to no_hit
    ranges = world.raycast([0.0, 0.0], math.pi / 2, angles, max_range=3.5, no_hit=3.5)
    np.testing.assert_allclose(ranges, [2.9, 3.5, 3.5, 3.5], atol=1e-9)


def test_raycast_extra_circles_are_seen_and_not_kept():
    world = ObstacleMap()
    ranges = world.raycast([0.0, 0.0], 0.0, [0.0], 10.0, extra_circles=[[3.0, 0.0, 0.5]])
    assert ranges[0] == pytest.approx(2.5)
    assert np.isinf(world.raycast([0.0, 0.0], 0.0, [0.0], 10.0)[0])
    assert world.distance([0.0, 0.0], extra_circles=[[3.0, 0.0, 0.5]])[0] == pytest.approx(2.5)


def test_sensor_inside_obstacle_reads_zero():
    world = ObstacleMap([Circle(0.0, 0.0, 1.0)])
    assert np.all(world.raycast([0.2, 0.0], 0.0, np.linspace(-3, 3, 7), 10.0) == 0.0)


@settings(max_examples=60, deadline=None)
@given(st.floats(-4.0, 4.0), st.floats(-4.0, 4.0), st.floats(-math.pi, math.pi))
def test_ray_end_points_lie_on_surfaces(x, y, heading):
    world = ObstacleMap([Circle(6.0, 1.0, 1.0), Circle(-6.0, -2.0, 0.7)],
                        [rectangle(-2.0, 5.0, 2.0, 6.0), wall(-8.0, -6.0, 8.0, -6.0)])
    origin = np.array([x, y])
    if world.distance(origin)[0] <= 0.0:
        return
    angles = np.linspace(-math.pi, math.pi, 90, endpoint=False)
    ranges = world.raycast(origin, heading, angles, max_range=30.0)
    hit = np.isfinite(ranges)
    beams = np.c_[np.cos(heading + angles[hit]), np.sin(heading + angles[hit])]
    ends = origin + ranges[hit, None] * beams
    np.testing.assert_allclose(world.distance(ends), 0.0, atol=1e-6)
    # no beam ever passes through an obstacle: points short of the hit are free
    before = origin + 0.98 * ranges[hit, None] * beams
    assert np.all(world.distance(before) > -1e-9)
    # and a free range never exceeds the distance-to-obstacle lower bound
    assert np.all(ranges >= world.distance(origin)[0] - 1e-9)


def test_from_dict_roundtrip_and_flat_lists():
    world = ObstacleMap.from_dict({'circles': [1.0, 2.0, 0.5, 4.0, 4.0, 1.0],
                                   'rectangles': [0.0, 0.0, 1.0, 1.0]})
    assert world.circles.shape == (2, 3) and len(world.polygons) == 1
    again = ObstacleMap.from_dict(world.to_dict())
    pts = np.random.default_rng(0).uniform(-2, 6, size=(50, 2))
    np.testing.assert_allclose(again.distance(pts), world.distance(pts))
    with pytest.raises(ValueError):
        ObstacleMap.from_dict({'circles': [1.0, 2.0]})
    with pytest.raises(ValueError):
        Polygon(((0, 0), (1, 1)))
    with pytest.raises(ValueError):
        ObstacleMap([[0.0, math.nan, 1.0]])


def test_random_field_is_seeded_and_keeps_clear():
    a = random_circle_field(np.random.default_rng(7), 20, (0, -5, 20, 5),
                            keep_clear=[(0.0, 0.0, 2.0), (20.0, 0.0, 2.0)], min_gap=0.5)
    b = random_circle_field(np.random.default_rng(7), 20, (0, -5, 20, 5),
                            keep_clear=[(0.0, 0.0, 2.0), (20.0, 0.0, 2.0)], min_gap=0.5)
    np.testing.assert_array_equal(a.circles, b.circles)
    assert len(a.circles) > 5
    assert a.distance([[0.0, 0.0], [20.0, 0.0]]).min() >= 2.0 - 1e-12
    c = a.circles
    gaps = np.hypot(c[:, None, 0] - c[None, :, 0], c[:, None, 1] - c[None, :, 1]) \
        - c[:, None, 2] - c[None, :, 2]
    assert np.all(gaps[~np.eye(len(c), dtype=bool)] >= 0.5 - 1e-12)
