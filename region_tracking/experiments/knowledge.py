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
What a Horizon Cover team knows against what it observes: where the gap to the bound is.

    python -m region_tracking.experiments.knowledge config/experiments/hc_tuning.yaml \
        --seed 2000 --runs 20 --comm-ranges inf 8 [--duration 300] [--out table.md]

Once per plan period of every run: *observed* is the share of the targets within sensing
range of some robot; *known* is the share of the true targets within ``KNOWN_RADIUS`` of a
live track (a target in view or a remembered one, predicted along its velocity) in the
Horizon Cover memory of some robot. What is observed is known, so a team can observe at
most what it knows; the upper bound, which knows every target, runs on the same seeds for
comparison. The gap to the bound splits into targets no robot knows of and known targets no
robot is near.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Optional

import numpy as np

from region_tracking.core.metrics import observed_mask
from region_tracking.experiments import scenario as scen
from region_tracking.experiments.runner import run_once

#: A true target counts as known when a track is this close (m).
KNOWN_RADIUS = 2.0


class KnowledgeProbe:
    """Per plan period: shares of the targets observed and known by the team."""

    def __init__(self, sensing_range: float) -> None:
        """Keep the sensing range (m); no periods yet."""
        self.sensing_range = float(sensing_range)
        self.observed: list[float] = []
        self.known: list[float] = []

    def __call__(self, now: float, poses: np.ndarray, targets: np.ndarray, planner,
                 plans: Optional[list] = None) -> None:
        """Record one plan period (the runner's probe)."""
        if not len(targets):
            return
        known = observed_mask(planner.strategy.tracks(now), targets, KNOWN_RADIUS)
        seen = observed_mask(poses[:, :2], targets, self.sensing_range)
        self.observed.append(float(seen.mean()))
        self.known.append(float((known | seen).mean()))


def measure(scenario: scen.Scenario, comm_range: float, seed: int) -> dict:
    """Return Observation, observed and known shares (%) of one Horizon Cover run."""
    probe = KnowledgeProbe(scenario.sensor_model().max_range)
    result = run_once(scenario, 'horizon_cover', comm_range, seed, probe=probe)
    return {'observation': result.observation,
            'observed': 100.0 * float(np.mean(probe.observed)),
            'known': 100.0 * float(np.mean(probe.known))}


def table(scenario: scen.Scenario, ranges: list, seeds: list) -> str:
    """Return the markdown table of the means (and the bound's Observation)."""
    bound = np.mean([run_once(scenario, 'upper_bound', math.inf, s).observation
                     for s in seeds])
    lines = [f'{scenario.name}, seeds {seeds[0]}..{seeds[-1]}, {scenario.duration:.0f} s: '
             f'upper bound {bound:.1f} %',
             '',
             '| radio range | Observation | known (any robot) | known / bound | '
             'Observation / known |',
             '|---|---|---|---|---|']
    for comm_range in ranges:
        rows = [measure(scenario, comm_range, s) for s in seeds]
        obs = np.mean([r['observation'] for r in rows])
        known = np.mean([r['known'] for r in rows])
        label = 'unlimited' if math.isinf(comm_range) else f'{comm_range:g} m'
        lines.append(f'| {label} | {obs:.1f} | {known:.1f} | {known / bound:.3f} | '
                     f'{obs / known:.3f} |')
    return '\n'.join(lines) + '\n'


def main(argv: Optional[list] = None) -> int:
    """Print (and optionally write) the knowledge table of a scenario."""
    parser = argparse.ArgumentParser(prog='knowledge', description=__doc__.splitlines()[1])
    parser.add_argument('scenario')
    parser.add_argument('--seed', type=int, default=2000)
    parser.add_argument('--runs', type=int, default=10)
    parser.add_argument('--duration', type=float, default=None)
    parser.add_argument('--comm-ranges', nargs='+', default=['inf', '8'])
    parser.add_argument('--out', default=None)
    args = parser.parse_args(argv)
    overrides = {'duration': args.duration} if args.duration else {}
    scenario = scen.load(args.scenario, overrides)
    ranges = [math.inf if r == 'inf' else float(r) for r in args.comm_ranges]
    text = table(scenario, ranges, list(range(args.seed, args.seed + args.runs)))
    print(text, end='')
    if args.out:
        with open(args.out, 'w') as f:
            f.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
