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

"""The planner's fast paths: separable densities as one product, reused field arrays."""

import numpy as np
import pytest
from region_tracking.core import density as dens
from region_tracking.core.density import density, Region
from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import FieldBuffers, Grid
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.team import TeamState
from region_tracking.core.urgency import urgency, utility


def _points(n, size, seed=3):
    return np.random.default_rng(seed).uniform(-5.0, size + 5.0, (n, 2))


@pytest.mark.parametrize('covs', [None, 'iso', 'diag', 'mixed'])
def test_product_equals_stamping(monkeypatch, covs):
    grid = Grid(0.0, 0.0, 50.0, 40.0, 1.0)
    pts = _points(14, 50.0)
    region = Region('gaussian', sigma=3.0)
    rng = np.random.default_rng(5)
    if covs == 'iso':
        cov = np.eye(2) * 0.25
    elif covs == 'diag':
        cov = np.array([np.diag(rng.uniform(0.05, 2.0, 2)) for _ in pts])
    elif covs == 'mixed':
        cov = np.array([np.diag(rng.uniform(0.05, 2.0, 2)) for _ in pts])
        cov[::3, 0, 1] = cov[::3, 1, 0] = 0.03
    else:
        cov = None
    fast = density(grid, pts, region, cov)
    monkeypatch.setattr(dens, '_use_product', lambda *args: False)
    slow = density(grid, pts, region, cov)
    # Only the cells exactly on a truncation boundary may differ (tail ~4e-6 of the peak).
    assert np.abs(fast - slow).max() <= 1e-5 * slow.max()


def test_density_out_is_overwritten():
    grid = Grid(0.0, 0.0, 30.0, 30.0, 1.0)
    pts = _points(5, 30.0)
    for region in (Region('gaussian'), Region('binary')):
        for cov in (None, np.eye(2) * 0.3):
            want = density(grid, pts, region, cov)
            out = np.full(grid.shape, 7.0)
            got = density(grid, pts, region, cov, out=out)
            assert got is out
            np.testing.assert_allclose(got, want, atol=1e-12)
    out = np.full(grid.shape, 7.0)
    assert not density(grid, np.zeros((0, 2)), Region(), None, out=out).any()


def test_urgency_utility_out():
    grid = Grid(0.0, 0.0, 20.0, 10.0, 0.5)
    d_t = density(grid, _points(3, 20.0), Region())
    d_r = density(grid, _points(2, 20.0, seed=4), Region())
    u = urgency(d_t, d_r, Region().peak(), 0.05)
    out = np.empty(grid.shape)
    np.testing.assert_array_equal(urgency(d_t, d_r, Region().peak(), 0.05, out), u)
    big_u = utility(u, grid, 3.0, 4.0, 10.0)
    np.testing.assert_array_equal(utility(u, grid, 3.0, 4.0, 10.0, np.empty(grid.shape)), big_u)


def test_field_buffers_never_hand_out_a_held_array():
    pool = FieldBuffers((4, 5), size=3)
    a = pool.take()
    b = pool.take()
    assert a is not b
    view = b[1:]
    del b
    c = pool.take()
    assert c is not a and c.base is None and c is not view.base
    del a
    assert pool.take() is not view.base    # a's array may come back, b's may not
    pool2 = FieldBuffers((2, 2), size=1)
    kept = [pool2.take() for _ in range(4)]
    assert len({id(k) for k in kept}) == 4


def test_plans_keep_their_fields():
    """A plan someone holds keeps its arrays; the next plan computes into other ones."""
    team = TeamState()
    team.update_pose('a', Pose2D(10.0, 10.0), np.diag([0.3, 0.2]), 0.0)
    team.update_targets('a', np.array([[20.0, 30.0], [35.0, 12.0]]), 0.0)
    planner = RegionPlanner(PlannerConfig())
    first = planner.plan('a', team, 0.0)
    saved = [first.urgency.copy(), first.utility.copy(), first.robot_density.copy(),
             first.target_density.copy()]
    team.update_targets('a', np.array([[5.0, 45.0]]), 0.1)
    for _ in range(3):
        second = planner.plan('a', team, 0.1)
    for old, new in zip(saved, (first.urgency, first.utility, first.robot_density,
                                first.target_density)):
        np.testing.assert_array_equal(old, new)
    assert not np.array_equal(second.urgency, first.urgency)
    fresh = RegionPlanner(PlannerConfig()).plan('a', team, 0.1)
    np.testing.assert_array_equal(fresh.utility, second.utility)
    assert (fresh.goal.x, fresh.goal.y) == (second.goal.x, second.goal.y)
