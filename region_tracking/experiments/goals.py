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
The goal table of a candidate strategy: paired against baselines, the bound and knowledge.

    python -m region_tracking.experiments.goals team_scale_9 --seed 9400 --runs 10 \
        --duration 600 --comm-ranges inf 24 8 --out docs/results/team_scale/team_scale_9

One process, runs in order (nice it; it is meant for a shared machine): for every seed, at
every range the candidate (default ``horizon_cover``, or a variant of the scenario) with the
knowledge probe of :mod:`region_tracking.experiments.knowledge` and every baseline, then the
centralised ``upper_bound`` once (the costliest run with a big team, so last; on the first
``--bound-runs`` seeds only, when given, and not at all with ``--no-bound``). Every finished
run is
appended to ``runs.csv`` at once and skipped when the command is run again (resumable), and
``table.md`` is rewritten after each seed: per range mean ± sd of every strategy, the
candidate's paired differences to each baseline (mean ± se over the seeds), its ratio to the
first baseline and to the bound, and the knowledge diagnostic (known / bound,
observed / known); ``league.md`` beside it has one row per range and strategy (mean ± sd,
the candidate's paired difference, whether it exceeds two standard errors, the ratio) and
per range the verdict against the best other strategy. The candidate defaults to the
planner's default strategy, the baselines to every other strategy of the registry.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
from typing import Optional

import numpy as np

from region_tracking.core import strategy as registry
from region_tracking.experiments import scenario as scen
from region_tracking.experiments.knowledge import KnowledgeProbe
from region_tracking.experiments.runner import run_once

FIELDS = ('strategy', 'comm_range', 'seed', 'observation', 'observed', 'known', 'wall_time')


def _key(row: dict) -> tuple:
    return row['strategy'], str(row['comm_range']), int(row['seed'])


def read_rows(path: str) -> list[dict]:
    """Return the rows of a runs.csv written by :func:`run_block` ([] if none)."""
    if not os.path.isfile(path):
        return []
    with open(path, newline='', encoding='utf-8') as handle:
        return list(csv.DictReader(handle))


def run_block(scenario: scen.Scenario, seeds: list, ranges: list, candidate: str,
              baselines: list, out: str, bound: bool = True,
              bound_runs: Optional[int] = None) -> list[dict]:
    """
    Run what runs.csv in out does not hold yet; return every row.

    The upper bound runs (when bound) on the first bound_runs seeds (None: every seed). A
    strategy that uses no teammate's message (``communicates`` False, e.g. COG Following)
    runs at the first range only; its row stands for the other ranges (the same run).
    """
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, 'runs.csv')
    rows = read_rows(path)
    done = {_key(r) for r in rows}
    new_file = not rows
    handle = open(path, 'a', newline='', encoding='utf-8')
    writer = csv.DictWriter(handle, fieldnames=FIELDS)
    if new_file:
        writer.writeheader()
    knows = hasattr(registry.get(scenario.planner_config(candidate, math.inf).strategy),
                    'tracks')
    with handle:
        for index, seed in enumerate(seeds):
            jobs = [(s, r) for r in ranges for s in [candidate] + list(baselines)]
            if bound and (bound_runs is None or index < bound_runs):
                jobs.append(('upper_bound', math.inf))
            for strategy, comm in jobs:
                label = scen.range_label(comm)
                if (strategy, str(label), seed) in done:
                    continue
                first = scen.range_label(ranges[0])
                if not _communicates(scenario, strategy) and (
                        strategy, str(first), seed) in done and label != first:
                    same = next(r for r in rows if _key(r) == (strategy, str(first), seed))
                    row = {**same, 'comm_range': label, 'wall_time': 0.0}
                else:
                    probe = (KnowledgeProbe(scenario.sensor_model().max_range)
                             if strategy == candidate and knows else None)
                    result = run_once(scenario, strategy, comm, seed, probe=probe)
                    row = {'strategy': strategy, 'comm_range': label, 'seed': seed,
                           'observation': round(result.observation, 4),
                           'observed': (round(100.0 * float(np.mean(probe.observed)), 4)
                                        if probe and probe.observed else ''),
                           'known': (round(100.0 * float(np.mean(probe.known)), 4)
                                     if probe and probe.known else ''),
                           'wall_time': round(result.wall_time, 2)}
                done.add((strategy, str(label), seed))
                writer.writerow(row)
                handle.flush()
                rows.append({k: str(v) for k, v in row.items()})
            write_table(scenario, rows, ranges, candidate, baselines, out)
    return rows


def _communicates(scenario: scen.Scenario, strategy: str) -> bool:
    """Return whether strategy's runs depend on the radio range (central planners: no)."""
    if strategy in scen.SIM_STRATEGIES:
        return False
    return registry.get(scenario.planner_config(strategy, math.inf).strategy).communicates


def _value(rows: list, strategy: str, label, seed: int,
           field: str = 'observation') -> Optional[float]:
    for r in rows:
        if _key(r) == (strategy, str(label), seed) and r.get(field, '') != '':
            return float(r[field])
    return None


def _nan(value: Optional[float]) -> float:
    return math.nan if value is None else value


def table(rows: list, ranges: list, candidate: str, baselines: list) -> str:
    """Return the markdown goal table of rows (seeds where every run of a range finished)."""
    seeds = sorted({int(r['seed']) for r in rows})
    bound = {s: _value(rows, 'upper_bound', 'inf', s) for s in seeds}
    head = (['radio range', 'seeds', 'bound', candidate] + baselines
            + [f'{candidate} - {b} (± se)' for b in baselines]
            + [f'{candidate} / {baselines[0]}', f'{candidate} / bound', 'known / bound',
               'observed / known'])
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for comm in ranges:
        label = scen.range_label(comm)
        names = [candidate] + list(baselines)
        full = [s for s in seeds
                if all(_value(rows, n, label, s) is not None for n in names)]
        if not full:
            continue
        obs = {n: np.array([_value(rows, n, label, s) for s in full]) for n in names}

        def ms(x: np.ndarray) -> str:
            sd = float(np.std(x, ddof=1)) if len(x) > 1 else 0.0
            return f'{float(np.mean(x)):.1f} ± {sd:.1f}'

        def diff(x: np.ndarray) -> str:
            se = float(np.std(x, ddof=1) / math.sqrt(len(x))) if len(x) > 1 else 0.0
            return f'{float(np.mean(x)):+.1f} ± {se:.1f}'

        with_bound = [s for s in full if bound[s] is not None]
        b = np.array([bound[s] for s in with_bound])
        c_b = np.array([_value(rows, candidate, label, s) for s in with_bound])
        known = np.array([_nan(_value(rows, candidate, label, s, 'known')) for s in full])
        known_b = np.array([_nan(_value(rows, candidate, label, s, 'known'))
                            for s in with_bound])
        cells = [('unlimited' if math.isinf(comm) else f'{label} m'),
                 f'{full[0]}..{full[-1]} ({len(full)})',
                 (ms(b) + (f' ({len(b)})' if len(b) < len(full) else '')) if len(b) else '']
        cells += [ms(obs[n]) for n in names]
        cells += [diff(obs[candidate] - obs[n]) for n in baselines]
        cells.append(f'{np.mean(obs[candidate]) / np.mean(obs[baselines[0]]):.3f}')
        cells.append(f'{np.mean(c_b) / np.mean(b):.3f}' if len(b) else '')
        finite = np.isfinite(known)
        finite_b = np.isfinite(known_b)
        cells.append(f'{np.mean(known_b[finite_b]) / np.mean(b[finite_b]):.3f}'
                     if finite_b.any() else '')
        cells.append(f'{np.mean(obs[candidate][finite]) / np.mean(known[finite]):.3f}'
                     if finite.any() else '')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'


def league(rows: list, ranges: list, candidate: str, baselines: list) -> str:
    """
    Return the Markdown league table: per range, one row per strategy, and the verdict.

    Seeds where every strategy of a range finished are paired; the verdict row says whether
    the candidate is ahead of every other strategy by more than two standard errors of the
    paired difference, and its ratio to the best other strategy's mean.
    """
    seeds = sorted({int(r['seed']) for r in rows})
    lines = ['| radio range | strategy | Observation % (mean ± sd) | '
             f'{candidate} − it (mean ± se) | > 2 se | {candidate} / it |',
             '|---|---|---|---|---|---|']
    names = [candidate] + [b for b in baselines if b != candidate]
    for comm in ranges:
        label = scen.range_label(comm)
        radio = 'unlimited' if math.isinf(comm) else f'{label} m'
        full = [s for s in seeds if all(_value(rows, n, label, s) is not None for n in names)]
        if not full:
            continue
        obs = {n: np.array([_value(rows, n, label, s) for s in full]) for n in names}
        ahead = []
        for n in names:
            sd = float(np.std(obs[n], ddof=1)) if len(full) > 1 else 0.0
            cells = [radio if n == candidate else '', n, f'{np.mean(obs[n]):.1f} ± {sd:.1f}']
            if n == candidate:
                cells += [f'({len(full)} seeds {full[0]}..{full[-1]})', '', '']
            else:
                d = obs[candidate] - obs[n]
                se = float(np.std(d, ddof=1) / math.sqrt(len(d))) if len(d) > 1 else math.nan
                ok = bool(np.mean(d) > 2.0 * se)
                ahead.append(ok)
                cells += [f'{np.mean(d):+.1f} ± {se:.1f}', 'yes' if ok else '**no**',
                          f'{np.mean(obs[candidate]) / np.mean(obs[n]):.3f}']
            lines.append('| ' + ' | '.join(cells) + ' |')
        others = [n for n in names if n != candidate]
        if others:
            best = max(others, key=lambda n: float(np.mean(obs[n])))
            ratio = float(np.mean(obs[candidate]) / np.mean(obs[best]))
            lines.append(f'| | **verdict** | best other: {best} | '
                         f'ahead of {sum(ahead)} of {len(ahead)} | '
                         f'{"**all**" if all(ahead) else "not all"} | {ratio:.3f} |')
    return '\n'.join(lines) + '\n'


def write_table(scenario: scen.Scenario, rows: list, ranges: list, candidate: str,
                baselines: list, out: str) -> str:
    """Write table.md (a title line and :func:`table`) and league.md to out; return table.md."""
    title = (f'{scenario.name}: {scenario.description}; {scenario.duration:.0f} s runs; '
             f'Observation % (mean ± sd), paired differences mean ± se over the seeds\n\n')
    text = title + table(rows, ranges, candidate, baselines)
    with open(os.path.join(out, 'table.md'), 'w', encoding='utf-8') as handle:
        handle.write(text)
    with open(os.path.join(out, 'league.md'), 'w', encoding='utf-8') as handle:
        handle.write(title + league(rows, ranges, candidate, baselines))
    return text


def main(argv: Optional[list] = None) -> int:
    """Run (or resume) a goal block and print its table."""
    parser = argparse.ArgumentParser(prog='goals', description=__doc__.splitlines()[1])
    parser.add_argument('scenario')
    parser.add_argument('--seed', type=int, required=True)
    parser.add_argument('--runs', type=int, default=10)
    parser.add_argument('--duration', type=float, default=None)
    parser.add_argument('--comm-ranges', nargs='+', default=['inf', '8'])
    parser.add_argument('--candidate', default=registry.DEFAULT,
                        help='a strategy or a variant of the scenario (default: the '
                             "planner's default)")
    parser.add_argument('--baselines', nargs='+', default=None,
                        help='default: every other strategy of the registry')
    parser.add_argument('--no-bound', action='store_true', help='skip the upper bound')
    parser.add_argument('--bound-runs', type=int, default=None,
                        help='run the upper bound on the first N seeds only')
    parser.add_argument('--out', required=True)
    args = parser.parse_args(argv)
    overrides = {'duration': args.duration} if args.duration else {}
    scenario = scen.load(args.scenario, overrides)
    ranges = [scen.parse_range(r) for r in args.comm_ranges]
    seeds = list(range(args.seed, args.seed + args.runs))
    baselines = args.baselines or [n for n in registry.NAMES if n != args.candidate]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'block.json'), 'w', encoding='utf-8') as handle:
        json.dump({'scenario': scenario.name, 'candidate': args.candidate,
                   'baselines': baselines, 'seeds': seeds, 'duration': scenario.duration,
                   'comm_ranges': [scen.range_label(r) for r in ranges]}, handle, indent=1)
    rows = run_block(scenario, seeds, ranges, args.candidate, baselines, args.out,
                     not args.no_bound, args.bound_runs)
    write_table(scenario, rows, ranges, args.candidate, baselines, args.out)
    with open(os.path.join(args.out, 'league.md'), encoding='utf-8') as handle:
        print(handle.read(), end='')
    return 0


if __name__ == '__main__':
    sys.exit(main())
