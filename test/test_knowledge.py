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

"""The runner's probe and the knowledge diagnostic (what a team knows vs observes)."""

import math

from region_tracking.experiments import knowledge, scenario as scen
from region_tracking.experiments.runner import run_once


def _fig3(duration):
    return scen.load('fig3', {'duration': duration})


def test_probe_is_called_once_per_plan_period_with_the_planner():
    calls = []
    run_once(_fig3(10.0), 'horizon_cover', math.inf, 3,
             probe=lambda now, poses, targets, planner, plans: calls.append(
                 (now, poses.shape, targets.shape, planner.strategy.name, plans)))
    assert [c[0] for c in calls] == [float(t) for t in range(10)]
    assert all(c[1] == (3, 3) and c[2] == (12, 2) and c[3] == 'horizon_cover' for c in calls)
    assert all(len(c[4]) == 3 and all(p.strategy == 'horizon_cover' for p in c[4])
               for c in calls)


def test_a_team_knows_at_least_what_it_observes():
    scenario = _fig3(200.0)
    probe = knowledge.KnowledgeProbe(scenario.sensor_model().max_range)
    run_once(scenario, 'horizon_cover', 8.0, 4, probe=probe)
    assert len(probe.known) == 200
    assert all(0.0 <= o <= k <= 1.0 for o, k in zip(probe.observed, probe.known))
    # lost targets are remembered for a while: some period knows more than it observes
    assert any(k > o for o, k in zip(probe.observed, probe.known))
    row = knowledge.measure(scenario, 8.0, 4)
    assert 0.0 < row['observed'] <= row['known'] <= 100.0
