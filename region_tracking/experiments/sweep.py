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
A sweep: every strategy x comm range x run of a scenario, spread over worker processes.

Outputs in the output directory: ``runs.csv`` (one row per run, with its seed),
``summary.csv`` and ``summary.md`` (mean and standard deviation of the Observation per
strategy and range), ``<name>.png`` (the paper's Figure 3 style: Observation vs comm range,
one line per strategy, standard-deviation error bars), ``scenario.yaml`` (what ran) and
``meta.json`` (wall time, workers, machine).
"""

from __future__ import annotations

import csv
import datetime
import json
import math
import multiprocessing
from multiprocessing.pool import Pool
import os
import platform
import resource
import time
from typing import Callable, Iterable, Optional, Union

import numpy as np
from region_tracking.core import strategy as registry
from region_tracking.experiments.cluster import DaskPool
from region_tracking.experiments.runner import run_job
from region_tracking.experiments.scenario import dump, parse_range, range_label, Scenario
from region_tracking.sim.central import CENTRAL

#: name -> label in tables and plots, of every strategy and centralised planner (their own
#: ``label``; a variant of a scenario is labelled by its own name).
LABELS = {**{name: cls.label or name for name, cls in registry.REGISTRY.items()},
          **{name: cls.label or name for name, cls in CENTRAL.items()}}
CSV_FIELDS = ['scenario', 'strategy', 'comm_range', 'run', 'seed', 'observation', 'sim_time',
              'wall_time', 'plans', 'exploring', 'isolated', 'overlap', 'max_separation',
              'reused_from']
#: Strategies whose runs do not depend on the comm range: those that use no communication
#: (``communicates = False``, e.g. COG Following, paper Sec. 4.1) and the centralised
#: planners, which know every target. With reuse_range_free they run once per seed, at the
#: first range, and that run stands for every range.
SILENT = tuple(name for name, cls in registry.REGISTRY.items() if not cls.communicates)
RANGE_FREE = SILENT + tuple(CENTRAL)


def jobs(scenario: Scenario) -> list[tuple]:
    """Return every (scenario, strategy, comm_range, run, seed) job of the sweep."""
    return [(scenario, strategy, comm, run, seed)
            for strategy in scenario.strategies
            for comm in scenario.comm_ranges
            for run, seed in enumerate(scenario.seeds())]


def run_sweep(scenario: Scenario, workers: Optional[int] = None, progress: bool = True,
              on_row: Optional[Callable[[dict], None]] = None,
              scheduler: Optional[str] = None) -> tuple[list[dict], float]:
    """
    Run every job (on workers processes; 1 = in this process); return (rows, wall s).

    With scenario.reuse_range_free, a RANGE_FREE strategy runs at the first range only and
    its rows are copied to the other ranges (reused_from names the range run; the
    isolated diagnostic, which depends on the range, is left empty in the copies). With
    scenario.reuse_identical_ranges the ranges run in waves, largest first: a (strategy,
    seed) whose last simulated run never had two robots farther apart than the next range r
    (max_separation <= r) is exactly that run at r (the planner kept every teammate), so its
    row is copied instead of simulated again.
    """
    todo = jobs(scenario)
    first = scenario.comm_ranges[0]
    if scenario.reuse_range_free:
        todo = [j for j in todo if j[1] not in RANGE_FREE or j[2] == first]
    waves = [todo]
    if scenario.reuse_identical_ranges:
        order = sorted({j[2] for j in todo}, reverse=True)
        waves = [[j for j in todo if j[2] == comm] for comm in order]
    workers = max(1, min(workers or scenario.workers, len(todo)))
    start = time.perf_counter()
    rows: list[dict] = []
    last: dict = {}          # (strategy, seed) -> row of its last simulated run
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(todo), desc=scenario.name, unit='run', smoothing=0.1)
    pool: Optional[Union[DaskPool, Pool]] = None
    try:
        if scheduler:       # a dask.distributed cluster (experiments/cluster.py)
            pool = DaskPool(scheduler, workers)
        elif workers > 1:
            pool = multiprocessing.get_context('fork').Pool(workers)
        for wave in waves:
            run_now = []
            for job in wave:
                done = last.get((job[1], job[4]))
                if done is not None and done['max_separation'] <= job[2]:
                    rows.append({**done, 'comm_range': range_label(job[2]), 'wall_time': 0.0,
                                 'isolated': '', 'reused_from': done['comm_range']})
                    if bar is not None:
                        bar.update(1)
                else:
                    run_now.append(job)
            results: Iterable[dict]
            if pool is None:
                results = map(run_job, run_now)
            else:
                # long jobs first keeps the two workers busy to the end
                results = pool.imap_unordered(run_job, sorted(run_now, key=_cost, reverse=True))
            for row in results:
                row['reused_from'] = ''
                rows.append(row)
                last[(row['strategy'], row['seed'])] = row
                if scenario.reuse_range_free and row['strategy'] in RANGE_FREE:
                    for comm in scenario.comm_ranges[1:]:
                        rows.append({**row, 'comm_range': range_label(comm), 'wall_time': 0.0,
                                     'isolated': '', 'reused_from': range_label(first)})
                if on_row is not None:
                    on_row(row)
                if bar is not None:
                    bar.update(1)
        if pool is not None:
            pool.close()
            pool.join()
    finally:
        if bar is not None:
            bar.close()
    rows.sort(key=lambda r: (scenario.strategies.index(r['strategy']),
                             scenario.comm_ranges.index(parse_range(r['comm_range'])),
                             r['run']))
    return rows, time.perf_counter() - start


def _cost(job: tuple) -> float:
    return 0.5 if job[1] in SILENT else 1.0


def summarise(rows: list[dict], scenario: Scenario) -> list[dict]:
    """Return mean and std (population, as over the 10 runs) per strategy and range."""
    table = []
    for strategy in scenario.strategies:
        for comm in scenario.comm_ranges:
            label = range_label(comm)
            values = [r['observation'] for r in rows
                      if r['strategy'] == strategy and r['comm_range'] == label]
            if not values:
                continue
            table.append({'strategy': strategy, 'comm_range': label, 'runs': len(values),
                          'mean': float(np.mean(values)), 'std': float(np.std(values)),
                          'min': float(np.min(values)), 'max': float(np.max(values))})
    return table


def markdown(summary: list[dict], scenario: Scenario) -> str:
    """Return the summary as a Markdown table: one row per strategy, one column per range."""
    labels = [range_label(c) for c in scenario.comm_ranges]
    head = '| strategy | ' + ' | '.join(
        'unlimited' if lab == 'inf' else f'{lab} m' for lab in labels) + ' |'
    lines = [head, '|---' * (len(labels) + 1) + '|']
    for strategy in scenario.strategies:
        cells = []
        for lab in labels:
            hit = [s for s in summary if s['strategy'] == strategy and s['comm_range'] == lab]
            cells.append(f"{hit[0]['mean']:.1f} ± {hit[0]['std']:.1f}" if hit else '')
        lines.append(f'| {LABELS.get(strategy, strategy)} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'


def paired(rows: list[dict], scenario: Scenario) -> str:
    """
    Return a Markdown table of each range's change from the first range, paired by seed.

    Every run i uses the same seed (same start, same target trajectories) at every range,
    so the per-seed difference isolates the effect of the range: mean ± standard error.
    """
    if len(scenario.comm_ranges) < 2:
        return ''
    labels = [range_label(c) for c in scenario.comm_ranges]
    first = labels[0]
    head = f'| change from {first} | ' + ' | '.join(
        'unlimited' if lab == 'inf' else f'{lab} m' for lab in labels[1:]) + ' |'
    lines = [head, '|---' * len(labels) + '|']
    by_key = {(r['strategy'], r['comm_range'], r['seed']): r['observation'] for r in rows}
    for strategy in scenario.strategies:
        cells = []
        for lab in labels[1:]:
            diffs = [by_key[(strategy, lab, seed)] - by_key[(strategy, first, seed)]
                     for seed in scenario.seeds()
                     if (strategy, lab, seed) in by_key and (strategy, first, seed) in by_key]
            if len(diffs) >= 2:
                se = float(np.std(diffs, ddof=1) / math.sqrt(len(diffs)))
                cells.append(f'{np.mean(diffs):+.1f} ± {se:.1f}')
            else:
                cells.append('')
        lines.append(f'| {LABELS.get(strategy, strategy)} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'


def read_rows(path: str) -> list[dict]:
    """Read a runs.csv back into rows (numbers as numbers, 'inf' kept as the label)."""
    rows = []
    with open(path, newline='', encoding='utf-8') as handle:
        for row in csv.DictReader(handle):
            comm = row['comm_range']
            rows.append({**row, 'comm_range': comm if comm == 'inf' else range_label(
                float(comm)), 'run': int(row['run']), 'seed': int(row['seed']),
                'observation': float(row['observation']), 'sim_time': float(row['sim_time']),
                'wall_time': float(row['wall_time']), 'plans': int(row['plans']),
                'exploring': float(row['exploring']),
                'isolated': float(row['isolated']) if row.get('isolated') else '',
                'overlap': float(row.get('overlap') or 'nan'),
                'max_separation': float(row.get('max_separation') or 'nan'),
                'reused_from': row.get('reused_from', '')})
    return rows


def plot(summary: list[dict], scenario: Scenario, path: str) -> None:
    """Draw Observation (%) vs comm range, one line per strategy, std error bars (Fig. 3)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    labels = [range_label(c) for c in scenario.comm_ranges]
    xs = np.arange(len(labels))
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=100)
    markers = {name: cls.marker for name, cls in registry.REGISTRY.items()}
    for k, strategy in enumerate(scenario.strategies):
        mean, std = [], []
        for lab in labels:
            hit = [s for s in summary if s['strategy'] == strategy and s['comm_range'] == lab]
            mean.append(hit[0]['mean'] if hit else math.nan)
            std.append(hit[0]['std'] if hit else math.nan)
        ax.errorbar(xs + (k - 1) * 0.06, mean, yerr=std, marker=markers.get(strategy, 'o'),
                    capsize=4, label=LABELS.get(strategy, strategy))
    ax.set_xticks(xs)
    ax.set_xticklabels(['Inf' if lab == 'inf' else str(lab) for lab in labels])
    ax.set_xlabel('Communication range (m)')
    ax.set_ylabel('Observation (%)')
    ax.set_title(f'{scenario.robots} robots, {scenario.targets} targets, '
                 f'{scenario.runs} runs x {scenario.duration / 60:g} min')
    ax.grid(True, alpha=0.3)
    ax.legend(loc='best')
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_outputs(rows: list[dict], scenario: Scenario, out_dir: str, wall: float,
                  workers: int) -> dict:
    """Write runs.csv, summary.csv, summary.md, the plot, scenario.yaml, meta.json."""
    os.makedirs(out_dir, exist_ok=True)
    paths = {name: os.path.join(out_dir, name) for name in
             ('runs.csv', 'summary.csv', 'summary.md', 'scenario.yaml', 'meta.json')}
    paths['plot'] = os.path.join(out_dir, f'{scenario.name}.png')
    with open(paths['runs.csv'], 'w', newline='', encoding='utf-8') as handle:
        writer = csv.DictWriter(handle, fieldnames=CSV_FIELDS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k, '') for k in CSV_FIELDS})
    summary = summarise(rows, scenario)
    with open(paths['summary.csv'], 'w', newline='', encoding='utf-8') as handle:
        writer = csv.DictWriter(handle, fieldnames=['strategy', 'comm_range', 'runs', 'mean',
                                                    'std', 'min', 'max'])
        writer.writeheader()
        writer.writerows(summary)
    with open(paths['summary.md'], 'w', encoding='utf-8') as handle:
        handle.write(f'Observation (%, Eq. 1), mean ± standard deviation over '
                     f'{scenario.runs} runs of {scenario.duration:g} s; scenario '
                     f'`{scenario.name}`, seeds {scenario.seed}..'
                     f'{scenario.seed + scenario.runs - 1}.\n\n')
        handle.write(markdown(summary, scenario))
        table = paired(rows, scenario)
        if table:
            handle.write('\nChange of the Observation from the first range, paired by seed '
                         '(mean ± standard error over the runs):\n\n' + table)
    plot(summary, scenario, paths['plot'])
    dump(scenario, paths['scenario.yaml'])
    usage = [resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                 resource.RUSAGE_CHILDREN)]
    meta = {'date': datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds'),
            'wall_time_s': wall, 'workers': workers, 'cpus': os.cpu_count(),
            'cpu_time_s': float(sum(u.ru_utime + u.ru_stime for u in usage)),
            'load_average': os.getloadavg(),
            'runs': len(rows), 'runs_executed': sum(1 for r in rows if not r.get('reused_from')),
            'sim_time_s': float(sum(r['sim_time'] for r in rows if not r.get('reused_from'))),
            'python': platform.python_version(), 'machine': platform.machine()}
    with open(paths['meta.json'], 'w', encoding='utf-8') as handle:
        json.dump(meta, handle, indent=2)
    return {'paths': paths, 'summary': summary, 'meta': meta}
