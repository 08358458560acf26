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
The simulated team end to end: `sim_team` with 3 robots and 12 targets for 40 s of sim time.

Everything runs over real DDS in separate processes (sim world, three `robot` processes,
recorder). Global Max (on Fast DDS and on Cyclone DDS) and COG Following run on the same seed
(same target trajectories) and each Observation is printed. From each bag: every robot moves,
its goals move, and the goals made while there was something to track lie nearer the true
targets of the moment than random points do.
Global Max beating COG Following is NOT asserted: at 60 s (and 120 s) the order is not
stable here (docs/team.md has the numbers).
"""

import json
import os

import numpy as np
import pytest
from region_tracking.tools.report import load_run

pytestmark = pytest.mark.ros

SEED = 3
#: Sim seconds: on seed 3 at 40 s every check holds with room (each robot moved 17-31 m and
#: published 110-140 goals; the tracking goals' median distance to a target 0.33-0.46 of the
#: random points'; 2026-12-25), as at 60 s (0.34-0.40).
DURATION = 40.0
RTF = 2.0


def run_team(ros_env, tmp_path, strategy, report):
    """Run sim_team once; return its result dict."""
    out = str(tmp_path / strategy)
    args = ['--robots', '3', '--targets', '12', '--duration', str(DURATION), '--seed',
            str(SEED), '--strategy', strategy, '--real-time-factor', str(RTF),
            '--output', out]
    if not report:
        args.append('--no-report')
    team = ros_env.start_module('region_tracking.tools.sim_team', *args, name=strategy)
    code = team.wait_exit(timeout=400)
    assert code == 0, team.output[-5000:]
    line = next(ln for ln in team.lines if ln.startswith('result: '))
    result = json.loads(line[len('result: '):])
    assert result['lost'] == [], team.output[-5000:]
    return result


def _tracking(run, name, t, own_only):
    """Return True if at time t the robot (own_only) or any robot reported a target."""
    names = [name] if own_only else list(run.robots)
    for other in names:
        latest = None
        for stamp, xy in run.robots[other].tracked:
            if stamp > t:
                break
            latest = xy
        if latest is not None and len(latest):
            return True
    return False


def check_run(run, name_prefix='', own_only=False):
    """
    Assert every robot moved and the team's goals followed the targets; return metres moved.

    Goals count while there was something to track (a target reported by the robot itself
    with own_only, as COG Following uses, else by any robot); goals made while exploring
    follow the patrol tour, not the targets. Those goals are pooled over the team and must
    lie nearer a true target of the moment than random points do.
    """
    rng = np.random.default_rng(0)
    assert sorted(run.robots) == ['robot1', 'robot2', 'robot3']
    travelled = {}
    goal_gap, random_gap = [], []
    for name, robot in sorted(run.robots.items()):
        label = name_prefix + name
        path = robot.path
        travelled[name] = float(np.sum(np.hypot(*np.diff(path[:, 1:], axis=0).T)))
        assert travelled[name] > 5.0, f'{label} moved only {travelled[name]:.1f} m'
        goals = np.array(robot.goal, dtype=float).reshape(-1, 3)
        assert len(goals) >= 20, f'{label} published {len(goals)} goals'
        # ... and the goals move (not one fixed point).
        assert np.ptp(goals[:, 1]) + np.ptp(goals[:, 2]) > 3.0, f'{label}: goals never move'
        for t, x, y in goals:
            targets = run.targets_at(t)
            if targets is None or not len(targets) or not _tracking(run, name, t, own_only):
                continue
            goal_gap.append(float(np.min(np.hypot(targets[:, 0] - x, targets[:, 1] - y))))
            points = rng.uniform(0.0, 50.0, size=(20, 2))
            random_gap.extend(np.min(np.hypot(targets[None, :, 0] - points[:, None, 0],
                                              targets[None, :, 1] - points[:, None, 1]),
                                     axis=1).tolist())
    assert len(goal_gap) >= 20, f'{name_prefix}: only {len(goal_gap)} goals made while tracking'
    assert np.median(goal_gap) < 0.8 * np.median(random_gap), \
        f'{name_prefix}goals median {np.median(goal_gap):.1f} m from the nearest target, ' \
        f'random points {np.median(random_gap):.1f} m'
    return travelled


@pytest.mark.both_rmws
@pytest.mark.timeout(600)
def test_team_with_global_max(ros_env, rmw, tmp_path):
    result = run_team(ros_env, tmp_path, 'global_max', report=True)
    print(f'\nObservation over {DURATION:g} s, seed {SEED}, {rmw}: Global Max '
          f'{result["observation"]:.1f} %')
    assert 0.0 < result['observation'] <= 100.0
    check_run(load_run(result['bag']), 'global_max ')
    assert os.path.isfile(result['report'])


@pytest.mark.timeout(600)
def test_team_with_cog_following(ros_env, tmp_path):
    """The same seed with COG Following (own targets only); the order of the two: docs/team.md."""
    result = run_team(ros_env, tmp_path, 'cog_following', report=False)
    print(f'\nObservation over {DURATION:g} s, seed {SEED}: COG Following '
          f'{result["observation"]:.1f} %')
    assert 0.0 < result['observation'] <= 100.0
    check_run(load_run(result['bag']), 'cog_following ', own_only=True)
