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
The Global Max overshoot, drawn: the paper's urgency next to Horizon Cover's worth map.

    python -m region_tracking.experiments.overshoot docs/results/overshoot.png

One robot (r1) watches a target 3 m east of it; a teammate (r2) is far away, nothing else is
known. Left: the paper's urgency u = Dt / (Dr + reg R(0)) (Global Max, Eq. 10) and
r1's Global Max goal: Dt and Dr are convolutions with the same region, so their ratio grows
without bound along the line from the robot through the target and the peak lies past the
target, away from the robot (the robot chases a point beyond its target and can lose it).
Right: what Horizon Cover scores for r1 at every place (the targets it would see over its
horizon if it drove there, travel time included, teammate staying): the best places are
around the targets, and the goal stays on them.
"""

from __future__ import annotations

import sys

import numpy as np

from region_tracking.core.coverage import coverage, HorizonConfig, predict
from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.team import TeamState

ROBOTS = {'r1': (20.0, 25.0), 'r2': (8.0, 8.0)}
TARGETS = {'r1': [(23.0, 25.0)], 'r2': []}


def picture() -> TeamState:
    """Return the team picture of the figure."""
    team = TeamState(peer_timeout=3.0, merge_radius=1.0)
    for name, xy in ROBOTS.items():
        team.update_pose(name, Pose2D(*xy), None, 0.0)
        team.update_targets(name, np.array(TARGETS[name]).reshape(-1, 2), 0.0)
    return team


def fields() -> dict:
    """Return the two fields, their goals and the scene."""
    team = picture()
    gm = RegionPlanner(PlannerConfig(strategy='global_max'))
    plan = gm.plan('r1', team, 0.0)
    hc = RegionPlanner(PlannerConfig().with_changes(strategy='horizon_cover',
                                                    cover_explore=False))
    hc_goal = hc.plan('r1', team, 0.0).goal
    grid = gm.grid
    xs, ys = grid.xs(), grid.ys()
    cand = np.column_stack([np.repeat(xs[None], len(ys), 0).ravel(),
                            np.repeat(ys[:, None], len(xs), 1).ravel()])
    targets = np.array(TARGETS['r1'])
    config = HorizonConfig(cover_radius=7.5, horizon=10.0)
    times = config.times()
    pred = predict(targets, np.zeros_like(targets), times, grid.bounds)
    cov = coverage(np.array([ROBOTS['r1']]), np.array([1.0]), cand, pred, times, 7.5)[0]
    mate = coverage(np.array([ROBOTS['r2']]), np.array([1.0]), np.array([ROBOTS['r2']]),
                    pred, times, 7.5)[0, 0]
    worth = (config.discount ** times)[:, None]
    score = ((cov | mate[None]) * worth[None]).sum(axis=(1, 2)).reshape(len(ys), len(xs))
    return {'urgency': plan.urgency, 'gm_goal': (plan.goal.x, plan.goal.y), 'score': score,
            'hc_goal': (hc_goal.x, hc_goal.y), 'targets': targets, 'bounds': grid.bounds}


def draw(path: str) -> dict:
    """Draw the figure to path; return the fields."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    f = fields()
    xmin, ymin, xmax, ymax = f['bounds']
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), dpi=100)
    panels = ((axes[0], f['urgency'], f['gm_goal'],
               'before: Global Max urgency u = Dt / (Dr + reg R(0))', 'Global Max goal'),
              (axes[1], f['score'], f['hc_goal'],
               'after: Horizon Cover worth of each place for r1', 'Horizon Cover goal'))
    for ax, field_, goal, title, label in panels:
        image = ax.imshow(field_, origin='lower', extent=(xmin, xmax, ymin, ymax),
                          cmap='viridis')
        fig.colorbar(image, ax=ax, shrink=0.8)
        ax.plot(*f['targets'].T, 'r*', markersize=12, label='targets')
        robots = np.array(list(ROBOTS.values()))
        ax.plot(*robots.T, 'ws', markersize=9, markeredgecolor='k', label='robots (r1, r2)')
        ax.plot(*goal, 'mx', markersize=12, markeredgewidth=3, label=label)
        circle = plt.Circle(ROBOTS['r1'], 8.0, fill=False, color='w', linestyle='--')
        ax.add_patch(circle)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel('x (m)')
        ax.set_ylabel('y (m)')
        ax.legend(loc='lower right', fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return f


def main(argv: list) -> int:
    """Draw the figure to argv[1] (default overshoot.png) and print both goals."""
    f = draw(argv[1] if len(argv) > 1 else 'overshoot.png')
    print(f"Global Max goal of r1: {f['gm_goal']}, its target at {TARGETS['r1'][0]}; "
          f"Horizon Cover goal: {f['hc_goal']}")
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
