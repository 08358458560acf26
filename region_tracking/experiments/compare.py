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
Goal tables of a sweep: our strategy against the baselines and the bound, paired by seed.

    python -m region_tracking.experiments.compare docs/results/beyond_fig3_report_c \
        [--ours horizon_cover] [--bound upper_bound]

Reads runs.csv and scenario.yaml of a sweep and writes ``compare.md`` next to them:
ratios of the means (ours / Global Max, ours / the bound), paired differences (ours - X, mean
± standard error over the seeds, and whether it exceeds two standard errors), and whether the
bound is at or above every strategy's mean in every cell.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from typing import Optional

import numpy as np

from region_tracking.experiments import scenario as scen
from region_tracking.experiments.sweep import LABELS, read_rows


def _by(rows: list[dict]) -> dict:
    return {(r['strategy'], r['comm_range'], r['seed']): r['observation'] for r in rows}


def paired(values: dict, a: str, b: str, label, seeds: list) -> Optional[tuple]:
    """Return (mean, se, n) of a - b over the seeds both ran at range label."""
    diffs = [values[(a, label, s)] - values[(b, label, s)] for s in seeds
             if (a, label, s) in values and (b, label, s) in values]
    if len(diffs) < 2:
        return None
    return (float(np.mean(diffs)), float(np.std(diffs, ddof=1) / math.sqrt(len(diffs))),
            len(diffs))


def tables(rows: list[dict], scenario: scen.Scenario, ours: str, bound: str) -> str:
    """Return the Markdown goal tables."""
    values = _by(rows)
    seeds = scenario.seeds()
    labels = [scen.range_label(c) for c in scenario.comm_ranges]
    head = ' | '.join('unlimited' if lab == 'inf' else f'{lab} m' for lab in labels)

    def mean(strategy, lab):
        vals = [values[(strategy, lab, s)] for s in seeds if (strategy, lab, s) in values]
        return float(np.mean(vals)) if vals else math.nan

    name = LABELS.get(ours, ours)
    out = [f'| ratio of means | {head} |', '|---' * (len(labels) + 1) + '|']
    for other, goal in (('global_max', 1.15), (bound, 0.90)):
        if other not in scenario.strategies:
            continue
        cells = []
        for lab in labels:
            ratio = mean(ours, lab) / mean(other, lab)
            if not math.isfinite(ratio):
                cells.append('not run')
                continue
            cells.append(f'{ratio:.3f}' + (' ✓' if ratio >= goal else ' ✗'))
        out.append(f'| {name} / {LABELS.get(other, other)} (goal >= {goal}) | '
                   + ' | '.join(cells) + ' |')
    out += ['', f'| paired difference (mean ± se) | {head} |', '|---' * (len(labels) + 1) + '|']
    for other in scenario.strategies:
        if other == ours:
            continue
        cells = []
        for lab in labels:
            p = paired(values, ours, other, lab, seeds)
            if p is None:
                cells.append('')
                continue
            sign = ' **>2se**' if p[0] > 2.0 * p[1] else (' <-2se' if p[0] < -2.0 * p[1]
                                                          else '')
            cells.append(f'{p[0]:+.1f} ± {p[1]:.1f}{sign}')
        out.append(f'| {name} − {LABELS.get(other, other)} | ' + ' | '.join(cells) + ' |')
    if bound in scenario.strategies:
        out += ['', f'| is the bound at or above every strategy? | {head} |',
                '|---' * (len(labels) + 1) + '|']
        cells = []
        for lab in labels:
            runs = [(mean(s, lab), s) for s in scenario.strategies
                    if s != bound and math.isfinite(mean(s, lab))]
            best = max(runs) if runs else (math.nan, '')
            ok = mean(bound, lab) >= best[0]
            cells.append(('yes' if ok else f'**no** ({LABELS.get(best[1], best[1])})')
                         + f' {mean(bound, lab):.1f} vs {best[0]:.1f}')
        out.append(f'| {LABELS.get(bound, bound)} vs best other | ' + ' | '.join(cells) + ' |')
    return '\n'.join(out) + '\n'


def main(argv: Optional[list] = None) -> int:
    """Write compare.md of a sweep directory and print it."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('out_dir')
    parser.add_argument('--ours', default='horizon_cover')
    parser.add_argument('--bound', default='upper_bound')
    args = parser.parse_args(argv)
    scenario = scen.load(os.path.join(args.out_dir, 'scenario.yaml'))
    rows = read_rows(os.path.join(args.out_dir, 'runs.csv'))
    text = (f'Goal tables of `{scenario.name}` (seeds {scenario.seed}..'
            f'{scenario.seed + scenario.runs - 1}, {scenario.runs} runs x {scenario.duration:g}'
            f' s), written by region_tracking.experiments.compare.\n\n'
            + tables(rows, scenario, args.ours, args.bound))
    with open(os.path.join(args.out_dir, 'compare.md'), 'w', encoding='utf-8') as handle:
        handle.write(text)
    print(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
