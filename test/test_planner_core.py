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

"""Core tests of the Region-based planner: grid, densities, urgency, strategies, team state."""

import math

import numpy as np
import pytest

from region_tracking.core.density import density, direct_density, rasterise, Region
from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import Grid
from region_tracking.core.planner import (patrol_goal, patrol_tour, Plan, PlannerConfig,
                                          RegionPlanner, STRATEGIES)
from region_tracking.core.strategy.local_gradient import limit_step
from region_tracking.core.team import merge_targets, TeamState
from region_tracking.core.urgency import travel_cost, urgency

#: The paper's strategies (this file tests these; others may add more to STRATEGIES).
PAPER_STRATEGIES = ('global_max', 'local_gradient', 'cog_following')
assert set(PAPER_STRATEGIES) <= set(STRATEGIES)

MODELS = [('gaussian', 'gaussian', 'gaussian'), ('delta', 'delta', 'binary'),
          ('gaussian', 'gaussian', 'binary'), ('delta', 'delta', 'gaussian')]


def paper_team(lone_reporter='r2'):
    """Section 3.2: six targets near (30, 30), two near (80, 80), one alone at (75, 35)."""
    rng = np.random.default_rng(7)
    group1 = np.array([30.0, 30.0]) + rng.uniform(-3.0, 3.0, (6, 2))
    group2 = np.array([80.0, 80.0]) + rng.uniform(-3.0, 3.0, (2, 2))
    lone = np.array([[75.0, 35.0]])
    team = TeamState(peer_timeout=3.0, merge_radius=1.0, comm_range=-1.0)
    team.update_pose('r1', Pose2D(30.0, 30.0), np.eye(2) * 0.25, 10.0)
    team.update_pose('r2', Pose2D(80.0, 80.0), np.eye(2) * 0.25, 10.0)
    team.update_pose('r3', Pose2D(20.0, 80.0), np.eye(2) * 0.25, 10.0)
    reports = {'r1': group1, 'r2': group2, 'r3': np.zeros((0, 2))}
    reports[lone_reporter] = np.vstack([reports[lone_reporter], lone])
    for name, targets in reports.items():
        team.update_targets(name, targets, 10.0)
    return team


def test_paper_worked_example_gaussian():
    planner = RegionPlanner(PlannerConfig(bounds=(0.0, 0.0, 100.0, 100.0)))
    plan = planner.plan('r3', paper_team(), 10.5)
    assert isinstance(plan, Plan)
    u, grid = plan.urgency, planner.grid
    at = {name: u[grid.cell_of(x, y)] for name, (x, y) in
          {'group1': (30, 30), 'group2': (80, 80), 'lone': (75, 35)}.items()}
    # Low over the watched groups, highest at the lone target.
    assert at['lone'] > 2.0 * at['group1'] > 0.0
    assert at['lone'] > 2.0 * at['group2'] > 0.0
    peak = np.unravel_index(np.argmax(u), u.shape)
    assert math.dist(grid.centre(*peak), (75.0, 35.0)) <= 2.0
    # Global Max sends the robot at (20, 80) towards (75, 35).
    assert math.dist((plan.goal.x, plan.goal.y), (75.0, 35.0)) <= 2.0
    assert plan.reason == 'peak of utility'
    assert plan.robots == 3 and plan.targets == 9


def test_api_defaults_validate():
    PlannerConfig().validate()
    with pytest.raises(ValueError, match='strategy'):
        PlannerConfig(strategy='nope').validate()
    with pytest.raises(ValueError, match='regularisation'):
        PlannerConfig(regularisation=0.0).validate()
    for strategy in PAPER_STRATEGIES:
        plan = RegionPlanner(PlannerConfig(strategy=strategy, bounds=(0, 0, 100, 100))).plan(
            'r1', paper_team(), 10.0)
        assert plan.goal.is_finite()


def test_density_matches_direct_convolution():
    grid = Grid(0.0, 0.0, 30.0, 30.0, 0.5)
    pts = np.array([[10.25, 12.25], [20.75, 8.25]])
    region = Region('gaussian', sigma=3.0)
    covs = np.array([np.eye(2) * 1.0, [[2.0, 0.5], [0.5, 1.0]]])
    fast = density(grid, pts, region, covs)
    slow = direct_density(grid, pts, region, covs)
    assert np.abs(fast - slow).max() <= 1e-3 * fast.max()
    assert rasterise(grid, pts).sum() == 2.0


def test_regularisation_and_cost():
    d_t = np.array([1.0, 0.0, 2.0])
    d_r = np.array([0.0, 0.0, 1.0])
    u = urgency(d_t, d_r, 1.0, 0.05)
    assert np.isfinite(u).all() and u[0] == pytest.approx(20.0) and u[1] == 0.0
    assert travel_cost(np.array([0.0, 10.0]), 10.0).tolist() == [1.0, 2.0]


def test_team_rejects_nan_and_merges():
    team = TeamState()
    assert not team.update_pose('a', Pose2D(math.nan, 0.0), None, 0.0)
    assert not team.update_targets('a', np.array([[0.0, math.inf]]), 0.0)
    merged = merge_targets([np.array([[1.0, 1.0]]), np.array([[1.5, 1.0]])], 1.0)
    assert merged.tolist() == [[1.25, 1.0]]


@pytest.mark.parametrize('cov', [None, np.eye(2) * 1.0, np.array([[2.0, 0.8], [0.8, 1.0]])])
@pytest.mark.parametrize('region_model', ['gaussian', 'binary'])
def test_every_density_path_matches_direct_convolution(cov, region_model):
    grid = Grid(0.0, 0.0, 24.0, 20.0, 0.5)
    # Delta points sit on cell centres, where the direct (rasterised) convolution is exact.
    pts = np.array([[8.25, 9.75], [15.75, 6.25], [-1.25, 10.25]])
    covs = None if cov is None else np.array([cov] * len(pts))
    region = Region(region_model, radius=4.0, sigma=2.0)
    fast = density(grid, pts, region, covs)
    slow = direct_density(grid, pts, region, covs)
    tolerance = 1e-5 if cov is None else 2e-3
    if cov is None and region_model == 'binary':
        # The off-grid point at x = -1.25 is lost by rasterising but not by the exact stamp.
        inside = grid.contains_points(pts)
        slow = direct_density(grid, pts[inside], region, covs)
        fast_inside = density(grid, pts[inside], region, covs)
        assert np.array_equal(fast_inside, slow)
        assert fast.sum() > fast_inside.sum()
    elif region_model == 'gaussian' and cov is None:
        slow = direct_density(grid, pts[:2], region, covs)
        assert np.abs(density(grid, pts[:2], region, covs) - slow).max() <= tolerance * slow.max()
    else:
        inside = grid.contains_points(pts)
        fast = density(grid, pts[inside], region, None if covs is None else covs[inside])
        slow = direct_density(grid, pts[inside], region, None if covs is None else covs[inside])
        assert np.abs(fast - slow).max() <= tolerance * slow.max()


def test_gaussian_disk_matches_continuous_probability():
    stats = pytest.importorskip('scipy.stats')
    grid = Grid(0.0, 0.0, 20.0, 20.0, 0.25)
    sigma, radius = 1.0, 4.0
    field = density(grid, np.array([[10.0, 10.0]]), Region('binary', radius=radius),
                    np.eye(2) * sigma ** 2)
    xs, ys = grid.xs(), grid.ys()
    d2 = (ys[:, None] - 10.0) ** 2 + (xs[None, :] - 10.0) ** 2
    exact = stats.ncx2.cdf(radius ** 2 / sigma ** 2, 2, d2 / sigma ** 2)
    assert np.abs(field - exact).max() < 0.06


def test_gaussian_gaussian_is_closed_form():
    grid = Grid(0.0, 0.0, 20.0, 20.0, 1.0)
    field = density(grid, np.array([[10.5, 10.5]]), Region('gaussian', sigma=3.0),
                    np.eye(2) * 4.0)
    assert field[10, 10] == pytest.approx(1.0 / (2.0 * math.pi * 13.0))
    assert field[10, 13] == pytest.approx(math.exp(-0.5 * 9.0 / 13.0) / (2 * math.pi * 13.0))


def test_delta_binary_counts_points_in_radius():
    grid = Grid(0.0, 0.0, 10.0, 10.0, 1.0)
    field = density(grid, np.array([[5.5, 5.5], [5.5, 5.5], [9.5, 9.5]]),
                    Region('binary', radius=2.0))
    assert field[5, 5] == 2.0 and field[5, 7] == 0.0 and field[5, 6] == 2.0
    assert field[9, 9] == 1.0 and field[0, 0] == 0.0


@pytest.mark.parametrize('models', MODELS)
def test_worked_example_every_model(models):
    robot, target, region = models
    planner = RegionPlanner(PlannerConfig(bounds=(0.0, 0.0, 100.0, 100.0), robot_model=robot,
                                          target_model=target, region_model=region,
                                          region_radius=12.0))
    plan = planner.plan('r3', paper_team(), 10.0)
    u, grid = plan.urgency, planner.grid
    lone, group1 = u[grid.cell_of(75.0, 35.0)], u[grid.cell_of(30.0, 30.0)]
    assert lone > 2.0 * group1 > 0.0
    if region == 'gaussian':
        assert math.dist((plan.goal.x, plan.goal.y), (75.0, 35.0)) <= 2.0
    else:
        # The hard disk makes rim cells that reach a group's targets but not its robot as
        # urgent as the lone target (a documented artefact of Eq. 6): the goal is one of them.
        assert u[grid.cell_of(plan.goal.x, plan.goal.y)] >= 0.9 * lone


def test_regularisation_decides_how_urgent_an_unwatched_target_is():
    grid_args = {'bounds': (0.0, 0.0, 100.0, 100.0), 'robot_model': 'delta',
                 'target_model': 'delta', 'region_model': 'binary'}
    for reg in (0.05, 0.5):
        planner = RegionPlanner(PlannerConfig(regularisation=reg, **grid_args))
        u = planner.plan('r3', paper_team(), 10.0).urgency
        assert u[35, 75] == pytest.approx(1.0 / reg)
        assert u[30, 30] <= 6.0 / (1.0 + reg) + 1e-9
        assert u[90, 5] == 0.0      # no target, no robot: zero, not 0 / 0
    with pytest.raises(ValueError):
        urgency(np.ones(2), np.zeros(2), 1.0, 0.0)


def test_local_gradient_climbs_stays_and_steps():
    config = PlannerConfig(strategy='local_gradient', bounds=(0.0, 0.0, 100.0, 100.0),
                           gradient_horizon=5.0)
    planner = RegionPlanner(config)
    # From (20, 80) nothing is within reach of the Gaussian tails: step 5 m towards the peak.
    plan = planner.plan('r3', paper_team(), 10.0)
    assert plan.reason.startswith('no utility here')
    assert math.dist((plan.goal.x, plan.goal.y), (20.0, 80.0)) == pytest.approx(5.0)
    heading = math.atan2(35.0 - 80.0, 74.5 - 20.0)
    assert plan.goal.yaw == pytest.approx(heading, abs=0.05)
    # A robot near the lone target climbs onto it.
    team = paper_team()
    team.update_pose('r3', Pose2D(71.2, 36.8), None, 10.0)
    plan = planner.plan('r3', team, 10.0)
    assert plan.reason == 'hill climb on utility'
    assert math.dist((plan.goal.x, plan.goal.y), (75.0, 35.0)) < \
        math.dist((71.2, 36.8), (75.0, 35.0))
    # On top of it, it stays.
    team.update_pose('r3', Pose2D(75.2, 35.3), None, 10.0)
    plan = planner.plan('r3', team, 10.0)
    assert plan.reason.startswith('at a local maximum')
    assert (plan.goal.x, plan.goal.y) == (75.2, 35.3)


def test_cog_following_uses_only_own_targets():
    planner = RegionPlanner(PlannerConfig(strategy='cog_following',
                                          bounds=(0.0, 0.0, 100.0, 100.0)))
    team = paper_team()
    plan = planner.plan('r2', team, 10.0)
    own = team.targets_of('r2', 10.0)
    assert (plan.goal.x, plan.goal.y) == pytest.approx(tuple(own.mean(axis=0)))
    assert plan.urgency is None and plan.robots == 1
    plan = planner.plan('r3', team, 10.0)   # r3 sees nothing: explores, never freezes
    assert plan.exploring and plan.goal.is_finite() and 'patrol waypoint' in plan.reason
    assert math.dist((plan.goal.x, plan.goal.y), (20.0, 80.0)) > 1.0


@pytest.mark.parametrize('strategy', PAPER_STRATEGIES)
def test_nothing_to_track_explores_and_never_freezes(strategy):
    planner = RegionPlanner(PlannerConfig(strategy=strategy, bounds=(0.0, 0.0, 50.0, 50.0)))
    team = TeamState()
    position = (25.0, 25.0)                 # the centre: every direction ties
    cells = set()
    for step in range(300):                 # the robot drives 1 m towards each goal
        team.update_pose('me', Pose2D(*position), None, float(step))
        team.update_targets('me', np.zeros((0, 2)), float(step))
        plan = planner.plan('me', team, float(step))
        assert plan.exploring and plan.goal.is_finite() and 'no target' in plan.reason
        assert math.dist((plan.goal.x, plan.goal.y), position) > 1.0
        position = limit_step(position, (plan.goal.x, plan.goal.y), 1.0)
        cells.add((int(position[0] // 10), int(position[1] // 10)))
    # No dithering: within one lap of the patrol tour it has been in (almost) every 10 m cell.
    assert len(cells) >= 20


def test_patrol_tour_is_a_closed_lattice_cycle():
    for bounds, spacing in (((0.0, 0.0, 50.0, 50.0), 10.0), ((-5.0, 0.0, 5.0, 3.0), 10.0),
                            ((0.0, 0.0, 1000.0, 300.0), 25.0)):
        grid = Grid.from_bounds(bounds, 1.0)
        tour = patrol_tour(grid, spacing)
        assert len(np.unique(tour, axis=0)) == len(tour) >= 4
        steps = np.linalg.norm(np.diff(np.vstack([tour, tour[:1]]), axis=0), axis=1)
        assert steps.max() <= 1.5 * spacing + 1e-9
        assert grid.contains_points(tour).all()
        index, goal = patrol_goal(tour, *tour[3])
        assert index == 4 % len(tour) and goal == tuple(tour[index])


def test_two_idle_robots_do_not_share_a_goal():
    planner = RegionPlanner(PlannerConfig(bounds=(0.0, 0.0, 50.0, 50.0)))
    team = TeamState()
    team.update_pose('a', Pose2D(10.0, 10.0), None, 0.0)
    team.update_pose('b', Pose2D(40.0, 40.0), None, 0.0)
    assert planner.plan('a', team, 0.0).goal != planner.plan('b', team, 0.0).goal


def test_team_expiry_range_and_merging():
    team = TeamState(peer_timeout=2.0, merge_radius=1.0, comm_range=30.0)
    team.update_pose('me', Pose2D(0.0, 0.0), None, 10.0)
    team.update_pose('near', Pose2D(20.0, 0.0), None, 10.0)
    team.update_pose('far', Pose2D(40.0, 0.0), None, 10.0)
    team.update_targets('me', np.array([[5.0, 5.0], [5.3, 5.0]]), 10.0)
    team.update_targets('near', np.array([[5.5, 5.0], [20.0, 3.0]]), 10.0)
    team.update_targets('far', np.array([[40.0, 3.0]]), 10.0)
    view = team.view('me', 11.0)
    assert view.names == ['me', 'near']
    # 5.0 and 5.3 (same robot) both link to 5.5 (other robot): one target; far is out of range.
    assert view.targets_xy.tolist() == [[pytest.approx(5.266666, abs=1e-5), 5.0], [20.0, 3.0]]
    team.update_pose('near', Pose2D(20.0, 0.0), None, 12.5)
    team.update_targets('me', np.array([[5.0, 5.0]]), 11.0)
    assert team.expire(12.5) == ['far']
    assert team.pose_of('me', 12.5) is None and 'me' in team.entries
    assert len(team.targets_of('me', 12.5)) == 1
    assert team.expire(13.5) == ['me']
    assert team.names() == ['near']
    with pytest.raises(LookupError):
        RegionPlanner(PlannerConfig()).plan('me', team, 13.5)
    team.forget('near')
    assert team.names() == []


def test_plan_applies_its_own_comm_range_and_timeout():
    team = paper_team()
    planner = RegionPlanner(PlannerConfig(bounds=(0.0, 0.0, 100.0, 100.0), comm_range=20.0))
    plan = planner.plan('r3', team, 10.0)
    assert plan.robots == 1 and plan.exploring
    planner = RegionPlanner(PlannerConfig(bounds=(0.0, 0.0, 100.0, 100.0), peer_timeout=1.0))
    team.update_pose('r3', Pose2D(20.0, 80.0), None, 20.0)
    plan = planner.plan('r3', team, 20.0)
    assert plan.robots == 1 and plan.exploring
    assert 'r1' in team.entries       # plan does not modify the team


def test_config_validation_reasons():
    cases = {'explore_spacing': 0.0, 'robot_model': 'point', 'region_model': 'square',
             'region_radius': 0.5,
             'grid_resolution': -1.0, 'comm_range': 0.0, 'peer_timeout': math.nan,
             'merge_radius': -1.0, 'cost_scale': 0.0, 'gradient_horizon': 0.1,
             'gaussian_cutoff': 1.0, 'bounds': (0.0, 0.0, -1.0, 5.0)}
    for name, value in cases.items():
        with pytest.raises(ValueError, match=name if name != 'bounds' else 'xmax'):
            PlannerConfig(**{name: value}).validate()
    with pytest.raises(ValueError, match='cells'):
        PlannerConfig(bounds=(0.0, 0.0, 1e5, 1e5)).validate()
    assert PlannerConfig().with_changes(strategy='local_gradient').strategy == 'local_gradient'
    with pytest.raises(ValueError, match='unknown'):
        PlannerConfig().with_changes(foo=1)


def test_grid_layout():
    grid = Grid.from_bounds([-10.0, 0.0, 10.0, 5.0], 0.5)
    assert grid.shape == (10, 40)
    assert grid.cell_of(-10.0, 0.0) == (0, 0) and grid.cell_of(10.0, 5.0) == (9, 39)
    assert grid.centre(0, 0) == (-9.75, 0.25)
    assert grid.contains(0.0, 5.0) and not grid.contains(0.0, 5.1)
    assert not grid.contains(math.nan, 1.0)
    with pytest.raises(ValueError):
        Grid(0.0, 0.0, 0.0, 1.0)


def test_plan_leaves_out_what_is_outside_the_bounds():
    team = TeamState()                       # no bounds: the planner's bounds apply
    team.update_pose('me', Pose2D(-20.0, 25.0), None, 0.0)
    team.update_targets('me', np.array([[10.0, 10.0], [80.0, 10.0]]), 0.0)
    team.update_pose('out', Pose2D(60.0, 60.0), None, 0.0)
    team.update_targets('out', np.array([[40.0, 40.0]]), 0.0)
    for strategy in PAPER_STRATEGIES:
        planner = RegionPlanner(PlannerConfig(strategy=strategy, bounds=(0.0, 0.0, 50.0, 50.0)))
        plan = planner.plan('me', team, 0.0)
        assert plan.goal.is_finite()
        assert 0.0 <= plan.goal.x <= 50.0 and 0.0 <= plan.goal.y <= 50.0
        assert plan.targets == 1 and plan.robots == 1
    assert (plan.goal.x, plan.goal.y) == (10.0, 10.0)


def test_reports_from_the_future_expire_after_a_clock_jump():
    team = TeamState(peer_timeout=2.0)
    team.update_pose('a', Pose2D(1.0, 1.0), None, 100.0)
    assert team.pose_of('a', 101.5) is not None and team.pose_of('a', 98.5) is not None
    assert team.expire(5.0) == ['a']        # clock reset to 5 s: the report is not current
