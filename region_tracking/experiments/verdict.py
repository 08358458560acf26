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

r"""
The verdict over many goal blocks: the candidate against every strategy in every cell.

    python -m region_tracking.experiments.verdict docs/results/issue33/report/* \
        --out docs/results/issue33/report/verdict.md

Reads each block directory written by :mod:`region_tracking.experiments.goals` (block.json,
runs.csv) and writes one row per scenario and radio range: the seeds, the candidate's mean,
the best other strategy and its mean, the paired difference to it (mean ± se), the smallest
paired margin over every other strategy in standard errors, how many strategies the
candidate leads by more than two standard errors, and the ratio to the best other.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from typing import Optional

import numpy as np

from region_tracking.experiments.goals import _value, read_rows


def cells(block_dir: str) -> list[dict]:
    """Return one verdict row per radio range of one goal block."""
    with open(os.path.join(block_dir, 'block.json'), encoding='utf-8') as handle:
        block = json.load(handle)
    rows = read_rows(os.path.join(block_dir, 'runs.csv'))
    candidate, others = block['candidate'], [b for b in block['baselines']
                                             if b != block['candidate']]
    out = []
    for label in block['comm_ranges']:
        seeds = [s for s in block['seeds']
                 if all(_value(rows, n, label, s) is not None for n in [candidate] + others)]
        if len(seeds) < 2:
            continue
        obs = {n: np.array([_value(rows, n, label, s) for s in seeds])
               for n in [candidate] + others}
        margins, ahead = [], 0
        for n in others:
            d = obs[candidate] - obs[n]
            se = float(np.std(d, ddof=1) / math.sqrt(len(d)))
            margins.append((float(np.mean(d)) / se if se > 0 else math.inf, n))
            ahead += bool(np.mean(d) > 2.0 * se)
        best = max(others, key=lambda n: float(np.mean(obs[n])))
        d = obs[candidate] - obs[best]
        out.append({'scenario': block['scenario'], 'radio': label, 'seeds': len(seeds),
                    'candidate': candidate, 'mean': float(np.mean(obs[candidate])),
                    'best': best, 'best_mean': float(np.mean(obs[best])),
                    'diff': float(np.mean(d)),
                    'se': float(np.std(d, ddof=1) / math.sqrt(len(d))),
                    'weakest': min(margins), 'ahead': ahead, 'of': len(others),
                    'ratio': float(np.mean(obs[candidate]) / np.mean(obs[best]))})
    return out


def markdown(rows: list[dict]) -> str:
    """Return the verdict table."""
    lines = ['| scenario | radio | seeds | candidate % | best other (%) | candidate − best '
             'other (± se) | weakest margin (se, vs) | ahead > 2 se | ratio to best other |',
             '|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        radio = 'unlimited' if r['radio'] == 'inf' else f"{r['radio']} m"
        weak, who = r['weakest']
        lines.append(f"| {r['scenario']} | {radio} | {r['seeds']} | {r['mean']:.1f} | "
                     f"{r['best']} ({r['best_mean']:.1f}) | {r['diff']:+.1f} ± {r['se']:.1f} | "
                     f"{weak:+.1f} ({who}) | {r['ahead']} of {r['of']}"
                     f"{' **all**' if r['ahead'] == r['of'] else ''} | {r['ratio']:.3f} |")
    met = sum(r['ahead'] == r['of'] for r in rows)
    lines.append('')
    lines.append(f'Cells where the candidate leads every other strategy by more than two '
                 f'standard errors: {met} of {len(rows)}.')
    return '\n'.join(lines) + '\n'


def main(argv: Optional[list] = None) -> int:
    """Print (and optionally write) the verdict over the block directories given."""
    parser = argparse.ArgumentParser(prog='verdict', description=__doc__.splitlines()[1])
    parser.add_argument('blocks', nargs='+')
    parser.add_argument('--out', default=None)
    args = parser.parse_args(argv)
    rows = [row for b in args.blocks if os.path.isfile(os.path.join(b, 'block.json'))
            for row in cells(b)]
    text = markdown(rows)
    print(text, end='')
    if args.out:
        with open(args.out, 'w', encoding='utf-8') as handle:
            handle.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
