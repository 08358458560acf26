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
Does the batch ranking hold on the real nodes? The team over DDS next to the batch runs.

For each seed and each strategy of the planner's registry (or those named with
--strategies), the whole team runs over DDS (tools/sim_team: the sim world plus one robot
process per robot, with localizer, navigator and planner, on sim time, unlimited radio
range) for --duration simulated seconds,
and the batch experiment runs the fig3 world for the same seed and duration. Not the same
trajectories (the DDS team starts on the southern edge and drives with VFH+; the batch robots
start at random and drive straight), so compare the ranking and the means, not seed by seed.

    python benchmarks/bench_team_ranking.py [--seeds 3] [--duration 300] [--rtf 1.0] \
        [--strategies horizon_cover global_max ...] [--out rows.json]

It takes about seeds x strategies x duration / rtf seconds (45 min for 3 seeds x 3
strategies x 300 s at 1x). Not part of `make bench` (run_all skips it unless asked:
RUN_TEAM_RANKING=1).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, 'test'))

from region_tracking.core.strategy import NAMES  # noqa: E402 - the registry, default first
from ros_harness import _claim_domain  # noqa: E402 - the test runs' domain locks, shared

STRATEGIES = NAMES


def dds_run(strategy: str, seed: int, duration: float, rtf: float, domain: int) -> float:
    """Run the team over DDS once; return its Observation (%)."""
    home = tempfile.mkdtemp(prefix='rt_rank_')
    env = {**os.environ, 'ROS_DOMAIN_ID': str(domain), 'ROS_HOME': home,
           'ROS_LOG_DIR': os.path.join(home, 'log'), 'ROS_AUTOMATIC_DISCOVERY_RANGE':
           'LOCALHOST', 'PYTHONUNBUFFERED': '1', 'PYTHONPATH': ROOT}
    cmd = [sys.executable, '-m', 'region_tracking.tools.sim_team', '--strategy', strategy,
           '--seed', str(seed), '--duration', str(duration), '--real-time-factor', str(rtf),
           '--no-record', '--no-report', '--output', os.path.join(home, 'out')]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True,
                          timeout=duration / rtf * 4 + 300)
    match = re.search(r'Observation: ([0-9.]+) %', done.stdout)
    if not match:
        raise RuntimeError(f'sim_team {strategy} seed {seed} failed: {done.stdout[-800:]}'
                           f'{done.stderr[-800:]}')
    return float(match.group(1))


def batch_run(strategy: str, seed: int, duration: float) -> float:
    """Run the batch fig3 world for the same seed and duration; return its Observation."""
    import math
    from region_tracking.experiments.runner import run_once
    from region_tracking.experiments.scenario import load
    return run_once(load('fig3', {'duration': duration}), strategy, math.inf, seed).observation


def run(seeds: int = 3, duration: float = 300.0, rtf: float = 1.0, first_seed: int = 5000,
        force: bool = False, strategies: tuple = STRATEGIES) -> list[dict]:
    """Return one row per strategy: DDS mean, batch mean, per seed (see the module)."""
    import numpy as np
    if not (force or os.environ.get('RUN_TEAM_RANKING')):
        return [{'name': 'team ranking over DDS', 'value': 'skipped', 'unit': '', 'goal': '',
                 'met': None, 'note': 'long (seeds x 3 x duration): set RUN_TEAM_RANKING=1 or '
                                      'run benchmarks/bench_team_ranking.py'}]
    domain, lock = _claim_domain()
    results: dict = {s: {'dds': [], 'batch': []} for s in strategies}
    try:
        for seed in range(first_seed, first_seed + seeds):
            for strategy in strategies:
                start = time.perf_counter()
                results[strategy]['dds'].append(dds_run(strategy, seed, duration, rtf, domain))
                results[strategy]['batch'].append(batch_run(strategy, seed, duration))
                print(f'seed {seed} {strategy}: DDS {results[strategy]["dds"][-1]:.1f} %, '
                      f'batch {results[strategy]["batch"][-1]:.1f} % '
                      f'({time.perf_counter() - start:.0f} s)', file=sys.stderr, flush=True)
    finally:
        os.close(lock)
    rows = []
    dds_means = {s: float(np.mean(v['dds'])) for s, v in results.items()}
    batch_means = {s: float(np.mean(v['batch'])) for s, v in results.items()}
    same = sorted(dds_means, key=dds_means.get) == sorted(batch_means, key=batch_means.get)
    for strategy, v in results.items():
        rows.append({'name': f'Observation over DDS, {strategy}', 'value':
                     round(dds_means[strategy], 1), 'unit': '%', 'goal': '', 'met': None,
                     'note': f"sd {np.std(v['dds']):.1f}; batch (fig3 world, same seeds) "
                             f"{batch_means[strategy]:.1f} ± {np.std(v['batch']):.1f}; per seed "
                             f"DDS {json.dumps([round(x, 1) for x in v['dds']])}, batch "
                             f"{json.dumps([round(x, 1) for x in v['batch']])}"})
    rows.append({'name': 'ranking over DDS = batch ranking', 'value': same, 'unit': '',
                 'goal': 'same order', 'met': same,
                 'note': f'{seeds} seeds from {first_seed} x {duration:g} s, '
                         f'real-time factor {rtf:g}'})
    return rows


if __name__ == '__main__':
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--seeds', type=int, default=3)
    parser.add_argument('--first-seed', type=int, default=5000)
    parser.add_argument('--duration', type=float, default=300.0)
    parser.add_argument('--rtf', type=float, default=1.0)
    parser.add_argument('--strategies', nargs='+', default=list(STRATEGIES))
    parser.add_argument('--out', default=None, help='also write the rows here (JSON)')
    args = parser.parse_args()
    rows = run(args.seeds, args.duration, args.rtf, args.first_seed, force=True,
               strategies=tuple(args.strategies))
    for row in rows:
        print(row)
    if args.out:
        with open(args.out, 'w', encoding='utf-8') as handle:
            json.dump(rows, handle, indent=1)
