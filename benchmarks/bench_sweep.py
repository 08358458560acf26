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
The paper's full fig3 sweep, timed: 3 strategies x 7 ranges x 10 runs x 600 s on 2 workers.

Goal: within 120 s on 2 cores. Rows: the wall time (meaningful on an otherwise idle
machine only: the load average is in the note), the CPU time of all workers / 2 (the wall
time on two idle cores), how many of the 210 results were simulated (COG Following runs once
per seed; a run in which every teammate stayed within a smaller range stands for it), and
where one run spends its CPU (planning vs the world loop).

    python benchmarks/bench_sweep.py [--runs N]      # fewer runs for a quick look
"""

import argparse
import os
import resource
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

GOAL = 120.0


def _cpu() -> float:
    usage = [resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    return float(sum(u.ru_utime + u.ru_stime for u in usage))


def run(runs: int = 10) -> list[dict]:
    """Time the fig3 sweep (runs per cell); return benchmark rows."""
    from region_tracking.experiments.runner import run_once
    from region_tracking.experiments.scenario import load
    from region_tracking.experiments.sweep import run_sweep
    scenario = load('fig3', {'runs': runs, 'workers': 2})
    scale = 10.0 / runs
    cpu0, wall0 = _cpu(), time.perf_counter()
    rows, _ = run_sweep(scenario, workers=2, progress=False)
    wall, cpu = time.perf_counter() - wall0, _cpu() - cpu0
    load_avg = os.getloadavg()[0]
    executed = sum(1 for r in rows if not r.get('reused_from'))
    out = [
        {'name': 'fig3 sweep wall time (2 workers)', 'value': round(wall * scale, 1),
         'unit': 's', 'goal': f'< {GOAL:g} s', 'met': wall * scale < GOAL,
         'note': f'{len(rows)} results x 600 s, {executed} simulated; load average {load_avg:.1f}'
                 + ('' if runs == 10 else f' ({runs} runs per cell, scaled to 10)')},
        {'name': 'fig3 sweep CPU time / 2 cores', 'value': round(cpu * scale / 2.0, 1),
         'unit': 's', 'goal': f'< {GOAL:g} s', 'met': cpu * scale / 2.0 < GOAL,
         'note': f'{cpu:.0f} CPU s in all workers: the wall time on two otherwise idle cores'},
        {'name': 'fig3 sweep runs simulated', 'value': executed, 'unit': 'runs', 'goal': '',
         'met': None, 'note': f'of {len(rows)} results (range-free and identical-range runs '
                              'reused, exactly)'},
    ]
    for row in out:
        print(row, flush=True)
    for rate, what in ((1.0, 'whole run'), (0.01, 'world loop only (1 plan per 100 s)')):
        single = load('fig3', {'plan_rate': rate})
        start = time.process_time()
        run_once(single, 'global_max', 16.0, 1000)
        out.append({'name': f'fig3 run CPU, global_max 16 m, {what}',
                    'value': round(time.process_time() - start, 2), 'unit': 's', 'goal': '',
                    'met': None, 'note': '600 simulated s, 3 robots planning at 1 Hz'
                                         if rate == 1.0 else 'the rest is planning'})
    return out


if __name__ == '__main__':
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--runs', type=int, default=10)
    for row in run(parser.parse_args().runs)[3:]:     # the sweep rows are printed by run()
        print(row)
