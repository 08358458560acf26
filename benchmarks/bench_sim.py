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
Speed of the simulated world and of the fig3 experiment.

- world step alone (3 robots, 12 targets, sensors off): simulated s per wall s;
- one fig3 run per strategy (600 simulated s, unlimited range), in this process: simulated s
  per wall s;
- the whole fig3 sweep (210 runs) on 2 workers: estimated from those runs (the sweep itself
  takes minutes, longer than a benchmark should), and, when `experiment fig3` has been run,
  the measured wall time from output/fig3/meta.json.
"""

import json
import math
import os
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _world_rate() -> dict:
    from region_tracking.experiments.runner import build_world
    from region_tracking.experiments.scenario import load
    scenario = load('fig3')
    world = build_world(scenario, seed=1)
    steps = 3000
    start = time.perf_counter()
    for _ in range(steps):
        world.step(scenario.dt)
    wall = time.perf_counter() - start
    return {'name': 'world model step (3 robots, 12 targets)', 'value': steps * scenario.dt / wall,
            'unit': 'sim s / wall s', 'goal': '', 'met': None,
            'note': f'{1e6 * wall / steps:.0f} us per {scenario.dt} s step'}


def run() -> list:
    """Return the benchmark rows."""
    from region_tracking.experiments.runner import run_once
    from region_tracking.experiments.scenario import load
    from region_tracking.experiments.sweep import jobs, RANGE_FREE
    scenario = load('fig3')
    rows = [_world_rate()]
    per_run = {}
    for strategy in scenario.strategies:
        result = run_once(scenario, strategy, math.inf, scenario.seed)
        per_run[strategy] = result.wall_time
        rows.append({'name': f'fig3 run, {strategy}', 'value': result.sim_time / result.wall_time,
                     'unit': 'sim s / wall s', 'goal': '', 'met': None,
                     'note': f'{result.sim_time:.0f} sim s in {result.wall_time:.2f} s, '
                             f'Observation {result.observation:.1f} %'})
    first = scenario.comm_ranges[0]
    todo = [job for job in jobs(scenario)
            if not (scenario.reuse_range_free and job[1] in RANGE_FREE and job[2] != first)]
    total = sum(per_run[job[1]] for job in todo)
    workers = 2
    estimate = total / workers
    rows.append({'name': 'fig3 sweep wall time, estimated (2 workers)', 'value': estimate,
                 'unit': 's', 'goal': '< 300 s', 'met': estimate < 300.0,
                 'note': f'{len(todo)} runs executed ({len(jobs(scenario))} results) x measured '
                         f'per-run cost / {workers} workers; assumes 2 free cores'})
    meta_path = os.path.join(ROOT, 'output', 'fig3', 'meta.json')
    if os.path.exists(meta_path):
        with open(meta_path, encoding='utf-8') as handle:
            meta = json.load(handle)
        load = meta.get('load_average', ['?'])[0]
        rows.append({'name': 'fig3 sweep wall time, measured', 'value': meta['wall_time_s'],
                     'unit': 's', 'goal': '< 300 s', 'met': meta['wall_time_s'] < 300.0,
                     'note': f"{meta['runs']} runs on {meta['workers']} workers, "
                             f"{meta['date']}, machine load average {load} at the end "
                             f'({meta_path})'})
        if 'cpu_time_s' in meta:
            rows.append({'name': 'fig3 sweep CPU time / 2 cores', 'value':
                         meta['cpu_time_s'] / 2.0, 'unit': 's', 'goal': '< 300 s',
                         'met': meta['cpu_time_s'] / 2.0 < 300.0,
                         'note': f"{meta['cpu_time_s']:.0f} CPU s in all workers: the wall "
                                 'time on two otherwise idle cores'})
    return rows


if __name__ == '__main__':
    for row in run():
        print(row)
