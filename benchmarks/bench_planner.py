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

"""
Planner update time: densities, urgency, utility and strategy, in one RegionPlanner.plan call.

Two scenarios, each with the Gaussian models (Eqs. 3, 5, 7) and the delta/binary models
(Eqs. 2, 4, 6): the paper's 50 x 50 m at 1 m with 3 robots and 12 targets (goal < 0.2 ms),
and 1 km x 1 km at 1 m with 50 robots and 500 targets (goal < 20 ms). Wall time is the best
of the repeats, CPU time the mean (the steadier of the two on a loaded machine). Next to
each, the same update with the densities from the direct-convolution baseline (rasterise
the point models, then a plain 2-D convolution with the sampled region kernel,
scipy.signal.convolve2d), and the largest difference between the two density fields
relative to their peak.

    python benchmarks/run_all.py --only planner
"""

import dataclasses
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from region_tracking.core.density import direct_density  # noqa: E402
from region_tracking.core.geometry import Pose2D  # noqa: E402
from region_tracking.core.planner import PlannerConfig, RegionPlanner  # noqa: E402
from region_tracking.core.strategy.paper_fields import peak  # noqa: E402
from region_tracking.core.team import TeamState  # noqa: E402
from region_tracking.core.urgency import urgency, utility  # noqa: E402

SCENARIOS = [('50m', 50.0, 3, 12, 0.2, 300), ('1km', 1000.0, 50, 500, 20.0, 9)]
MODELS = [('gaussian', ('gaussian', 'gaussian', 'gaussian')),
          ('delta_binary', ('delta', 'delta', 'binary'))]


def make_team(robots: int, targets: int, size: float, seed: int = 1,
              snap: bool = False) -> TeamState:
    """
    Return a team of robots spread uniformly, each reporting its share of the targets.

    With snap, every position is a cell centre at least 5 m from the edges: there the direct
    baseline's rasterisation is exact for delta points and loses no Gaussian mass, so the
    two density computations can be compared.
    """
    rng = np.random.default_rng(seed)
    team = TeamState()
    low, high = (5.0, size - 5.0) if snap else (0.0, size)
    spots = rng.uniform(low, high, (targets, 2))
    if snap:
        spots = np.floor(spots) + 0.5
    for index in range(robots):
        name = f'robot{index:03d}'
        x, y = rng.uniform(low, high, 2)
        if snap:
            x, y = np.floor(x) + 0.5, np.floor(y) + 0.5
        team.update_pose(name, Pose2D(float(x), float(y)), np.diag([0.3, 0.2]), 0.0)
        team.update_targets(name, spots[index::robots], 0.0)
    return team


def direct_plan(planner: RegionPlanner, team: TeamState) -> tuple:
    """Run the update of planner.plan (global_max) with densities by direct convolution."""
    config = planner.config
    view = TeamState(config.peer_timeout, config.merge_radius, config.comm_range)
    view.entries = team.entries
    view = view.view('robot000', 0.0)
    robot_covs = None
    if config.robot_model == 'gaussian':
        robot_covs = np.array(list(view.covariances))
    target_covs = None
    if config.target_model == 'gaussian':
        target_covs = np.array([np.eye(2) * config.target_sigma ** 2] * len(view.targets_xy))
    d_r = direct_density(planner.grid, view.positions, planner.region, robot_covs,
                         config.gaussian_cutoff, kernel_cutoff=config.gaussian_cutoff)
    d_t = direct_density(planner.grid, view.targets_xy, planner.region, target_covs,
                         config.gaussian_cutoff, kernel_cutoff=config.gaussian_cutoff)
    u = urgency(d_t, d_r, planner.region.peak(), config.regularisation)
    me = view.positions[view.self_index]
    big_u = utility(u, planner.grid, me[0], me[1], config.cost_scale)
    return planner.grid.centre(*peak(big_u)), d_r, d_t


def timed(function, repeats: int) -> tuple[float, float, float]:
    """
    Return (best wall, median wall, mean CPU) time of function() over repeats calls, ms.

    The best wall time is the least disturbed by the other jobs on a shared machine; the CPU
    time of this process (single-threaded code) is what an unloaded machine would take.
    """
    times, cpu = [], 0.0
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        function()
        times.append(time.perf_counter() - start)
        cpu += time.process_time() - start_cpu
    return 1e3 * min(times), 1e3 * statistics.median(times), 1e3 * cpu / repeats


def run() -> list:
    """Return the benchmark rows."""
    rows = []
    for label, size, n_robots, n_targets, goal_ms, repeats in SCENARIOS:
        team = make_team(n_robots, n_targets, size)
        for model_name, (robot, target, region) in MODELS:
            planner = RegionPlanner(PlannerConfig(
                bounds=(0.0, 0.0, size, size), robot_model=robot, target_model=target,
                region_model=region))
            fast_ms, fast_median, fast_cpu = timed(lambda: planner.plan('robot000', team, 0.0),
                                                   repeats)
            base_repeats = max(1, repeats // 30) if size < 100 else 1
            base_ms, _, base_cpu = timed(lambda: direct_plan(planner, team), base_repeats)
            # Accuracy: no target merging, so every point stays on its cell centre.
            exact = RegionPlanner(dataclasses.replace(planner.config, merge_radius=0.0))
            snapped = make_team(n_robots, n_targets, size, snap=True)
            plan = exact.plan('robot000', snapped, 0.0)
            _, d_r, d_t = direct_plan(exact, snapped)
            error = float(max(np.abs(plan.robot_density - d_r).max() / d_r.max(),
                              np.abs(plan.target_density - d_t).max() / d_t.max()))
            what = (f'{size:g} x {size:g} m at 1 m, {n_robots} robots, {n_targets} targets, '
                    f'{robot}/{target}/{region}')
            rows.append({'name': f'plan_{label}_{model_name}', 'value': fast_ms, 'unit': 'ms',
                         'goal': f'< {goal_ms:g} ms', 'met': fast_ms < goal_ms,
                         'note': f'{what}; wall time, best of {repeats}, median '
                                 f'{fast_median:.3g} ms, load average {os.getloadavg()[0]:.1f}'})
            rows.append({'name': f'plan_{label}_{model_name}_cpu', 'value': fast_cpu,
                         'unit': 'ms', 'goal': f'< {goal_ms:g} ms', 'met': fast_cpu < goal_ms,
                         'note': f'{what}; CPU time of this process per plan, mean of '
                                 f'{repeats}'})
            rows.append({'name': f'plan_{label}_{model_name}_direct_baseline', 'value': base_ms,
                         'unit': 'ms', 'goal': '', 'met': None,
                         'note': f'{what}; densities by direct convolution, best of '
                                 f'{base_repeats}; {base_ms / fast_ms:.0f}x the planner; CPU '
                                 f'{base_cpu:.4g} ms'})
            rows.append({'name': f'density_{label}_{model_name}_vs_direct', 'value': error,
                         'unit': 'rel. max diff', 'goal': '< 0.01', 'met': error < 0.01,
                         'note': 'largest |fast - direct| of Dr and Dt over its peak, points '
                                 'on cell centres >= 5 m inside the bounds'})
    return rows


if __name__ == '__main__':
    for row in run():
        print(row)
