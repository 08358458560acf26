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
The simulated team end to end: `sim_team` with 3 robots and 12 targets for 60 s of sim time.

Everything runs over real DDS in separate processes (sim world, three `robot` processes,
recorder). Global Max and COG Following run on the same seed (same target trajectories);
Global Max must score the higher Observation. From the Global Max bag: every robot moves,
and its goals follow the targets (nearer the true targets of the moment than random points
are, and they move).
"""

import json
import os

import numpy as np
import pytest
from region_tracking.tools.report import load_run

SEED = 3
DURATION = 60.0
RTF = 2.0
RESULTS = {}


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


@pytest.mark.timeout(900)
def test_global_max_beats_cog_following(ros_env, tmp_path):
    gm = run_team(ros_env, tmp_path, 'global_max', report=True)
    cog = run_team(ros_env, tmp_path, 'cog_following', report=False)
    RESULTS.update(global_max=gm['observation'], cog_following=cog['observation'])
    gm_obs, cog_obs = gm['observation'], cog['observation']
    print(f'\nObservation over {DURATION:g} s, seed {SEED}: Global Max {gm_obs:.1f} %, '
          f'COG Following {cog_obs:.1f} %')
    assert 0.0 <= cog['observation'] <= 100.0 and 0.0 <= gm['observation'] <= 100.0

    run = load_run(gm['bag'])
    rng = np.random.default_rng(0)
    assert sorted(run.robots) == ['robot1', 'robot2', 'robot3']
    for name, robot in sorted(run.robots.items()):
        path = robot.path
        travelled = float(np.sum(np.hypot(*np.diff(path[:, 1:], axis=0).T)))
        assert travelled > 5.0, f'{name} moved only {travelled:.1f} m'
        goals = np.array(robot.goal, dtype=float).reshape(-1, 3)
        assert len(goals) >= 20, f'{name} published {len(goals)} goals'
        # Goals follow the targets: nearer a true target of that moment than random points.
        goal_gap, random_gap = [], []
        for t, x, y in goals:
            targets = run.targets_at(t)
            if targets is None or not len(targets):
                continue
            goal_gap.append(float(np.min(np.hypot(targets[:, 0] - x, targets[:, 1] - y))))
            points = rng.uniform(0.0, 50.0, size=(20, 2))
            random_gap.extend(np.min(np.hypot(targets[None, :, 0] - points[:, None, 0],
                                              targets[None, :, 1] - points[:, None, 1]),
                                     axis=1).tolist())
        assert np.median(goal_gap) < 0.8 * np.median(random_gap), \
            f'{name}: goals median {np.median(goal_gap):.1f} m from the nearest target, ' \
            f'random points {np.median(random_gap):.1f} m'
        # ... and move with them (not one fixed point).
        assert np.ptp(goals[:, 1]) + np.ptp(goals[:, 2]) > 3.0, f'{name}: goals never move'
    assert os.path.isfile(gm['report'])
    assert gm_obs > cog_obs, f'Global Max {gm_obs:.1f} % <= COG Following {cog_obs:.1f} %'
