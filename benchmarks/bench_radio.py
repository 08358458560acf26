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
Observation against radio loss and delay: Global Max, Region Plus, Horizon Cover.

The batch experiment (experiments/runner.py, no DDS) of the paper's Fig. 3 world (3 robots,
12 random targets, 50 x 50 m, unlimited range) with every team report passed through the
radio model of region_tracking.sim.radio: loss 0, 10, 30, 50 % and delay 0, 0.5, 2 s (jitter
a quarter of the delay), plus a partition that splits robot1 from the others from 100 to
300 s and heals. Seeds 2000..2000+runs-1 (a block nobody tuned on), 600 s each.

    python benchmarks/bench_radio.py [--runs 5] [--duration 600] \
        [--out benchmarks/results/radio.md]

"Smooth" (the goal): from each cell to the next worse loss or delay the mean Observation
drops by at most 5 points, and the worst cell keeps at least 80 % of the perfect radio's.
"""

import argparse
import itertools
import json
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from region_tracking.experiments import scenario as scenarios  # noqa: E402
from region_tracking.experiments.runner import run_once  # noqa: E402
from region_tracking.sim.radio import Partition, Radio, RadioConfig  # noqa: E402

STRATEGIES = ('global_max', 'region_plus', 'horizon_cover')
LOSSES = (0.0, 0.1, 0.3, 0.5)
DELAYS = (0.0, 0.5, 2.0)
SEED = 2000
PARTITION = Partition(100.0, 300.0, (('robot1',), ('robot2', 'robot3')))


def observe(strategy: str, config: RadioConfig, runs: int, duration: float) -> list:
    """Return the Observation (%) of runs seeds with the radio config."""
    scenario = scenarios.load('fig3', {'duration': duration})
    out = []
    for run in range(runs):
        seed = SEED + run
        radio = Radio(config, seed=seed)
        out.append(run_once(scenario, strategy, float('inf'), seed, run, radio=radio)
                   .observation)
    return out


def table(runs: int = 5, duration: float = 600.0, strategies=STRATEGIES) -> dict:
    """Return {strategy: {(loss, delay) or 'partition': [observations]}}."""
    result = {}
    for strategy in strategies:
        cells = {}
        for loss, delay in itertools.product(LOSSES, DELAYS):
            cells[(loss, delay)] = observe(strategy, RadioConfig(loss, delay, delay / 4.0),
                                           runs, duration)
        cells['partition'] = observe(strategy, RadioConfig(partitions=(PARTITION,)), runs,
                                     duration)
        result[strategy] = cells
    return result


def smoothness(cells: dict) -> tuple[float, float]:
    """Return (largest drop between neighbouring cells, worst cell / perfect radio)."""
    mean = {k: statistics.mean(v) for k, v in cells.items() if k != 'partition'}
    drops = []
    for (loss, delay), value in mean.items():
        for nxt in ((_next(LOSSES, loss), delay), (loss, _next(DELAYS, delay))):
            if None not in nxt:
                drops.append(value - mean[nxt])
    return max(drops), min(mean.values()) / mean[(0.0, 0.0)]


def _next(values, value):
    i = values.index(value)
    return values[i + 1] if i + 1 < len(values) else None


def markdown(result: dict, runs: int, duration: float, seconds: float) -> str:
    """Return the results page."""
    lines = ['# Observation against radio loss and delay', '',
             f'Batch experiment (benchmarks/bench_radio.py), Fig. 3 world: 3 robots, 12 random '
             f'targets, 50 x 50 m, unlimited range; {runs} runs of {duration:g} s per cell '
             f'(seeds {SEED}..{SEED + runs - 1}); jitter = delay / 4; mean Observation % '
             f'(min-max). Partition: robot1 cut off from robot2 + robot3 from 100 to 300 s, '
             f'then healed, perfect radio otherwise. {seconds:.0f} s of CPU.', '']
    for strategy, cells in result.items():
        lines += [f'## {strategy}', '', '| loss \\ delay | ' +
                  ' | '.join(f'{d:g} s' for d in DELAYS) + ' |',
                  '|---|' + '---|' * len(DELAYS)]
        for loss in LOSSES:
            row = [f'{statistics.mean(cells[(loss, d)]):.1f} ({min(cells[(loss, d)]):.1f}-'
                   f'{max(cells[(loss, d)]):.1f})' for d in DELAYS]
            lines.append(f'| {loss:.0%} | ' + ' | '.join(row) + ' |')
        drop, ratio = smoothness(cells)
        part = cells['partition']
        lines += ['', f'Partition that heals: {statistics.mean(part):.1f} '
                  f'({min(part):.1f}-{max(part):.1f}). Largest drop between neighbouring '
                  f'cells {drop:.1f} points; worst cell {ratio:.0%} of the perfect radio.', '']
    return '\n'.join(lines)


def run(runs: int = 1, duration: float = 300.0) -> list:
    """Return benchmark rows (short by default: make bench)."""
    start = time.process_time()
    result = table(runs, duration)
    rows = []
    for strategy, cells in result.items():
        drop, ratio = smoothness(cells)
        worst = min(statistics.mean(v) for k, v in cells.items() if k != 'partition')
        rows.append({'name': f'radio {strategy}: worst cell / perfect', 'value': round(ratio, 3),
                     'unit': 'ratio', 'goal': '>= 0.8', 'met': ratio >= 0.8,
                     'note': f'largest neighbour drop {drop:.1f} points (goal <= 5); worst '
                             f'{worst:.1f} %, perfect {statistics.mean(cells[(0.0, 0.0)]):.1f}'
                             f' %; {runs} x {duration:g} s per cell'})
        rows.append({'name': f'radio {strategy}: largest drop between neighbours',
                     'value': round(drop, 2), 'unit': 'points', 'goal': '<= 5',
                     'met': drop <= 5.0, 'note': 'loss 0/10/30/50 %, delay 0/0.5/2 s'})
    rows.append({'name': 'radio benchmark CPU', 'value': round(time.process_time() - start, 1),
                 'unit': 's', 'goal': '-', 'met': True, 'note': ''})
    return rows


def main() -> int:
    """Run the full table and write the results page."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--runs', type=int, default=5)
    parser.add_argument('--duration', type=float, default=600.0)
    parser.add_argument('--strategies', nargs='+', default=list(STRATEGIES))
    parser.add_argument('--out', default=os.path.join(os.path.dirname(HERE), 'docs',
                                                      'results', 'radio.md'))
    options = parser.parse_args()
    start = time.process_time()
    result = table(options.runs, options.duration, options.strategies)
    page = markdown(result, options.runs, options.duration, time.process_time() - start)
    with open(options.out, 'w', encoding='utf-8') as out:
        out.write(page + '\n')
    print(page)
    summary = {s: {str(k): v for k, v in cells.items()} for s, cells in result.items()}
    with open(os.path.splitext(options.out)[0] + '.json', 'w', encoding='utf-8') as out:
        json.dump(summary, out, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
