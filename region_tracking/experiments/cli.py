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
experiment: batch studies of the Region-based Approach in the simulated world (no DDS).

    experiment fig3                         # the paper's Section 4.1 study -> output/fig3/
    experiment run my_study.yaml            # any scenario file (or a packaged name)
    experiment run fig3 --runs 2 --duration 60 --workers 1 --out /tmp/quick
    experiment replay fig3 --strategy global_max --comm-range 16 --seed 1003
    experiment report output/fig3           # re-write summary and plot from runs.csv
    experiment list                         # the packaged scenarios

A scenario file is documented in region_tracking/experiments/scenario.py and docs/experiments.md.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import sys
from typing import Optional

from region_tracking.experiments import scenario as scen
from region_tracking.experiments.runner import run_once
from region_tracking.experiments.sweep import (markdown, paired, read_rows, run_sweep,
                                               write_outputs)


def _overrides(args) -> dict:
    return {'runs': args.runs, 'duration': args.duration, 'workers': args.workers,
            'seed': args.seed, 'plan_rate': args.plan_rate, 'dt': args.dt,
            'strategies': args.strategies,
            'comm_ranges': args.comm_ranges}


def _sweep(name: str, args) -> int:
    scenario = scen.load(name, _overrides(args))
    out = args.out or os.path.join('output', scenario.name)
    rows, wall = run_sweep(scenario, scenario.workers, progress=not args.quiet,
                           scheduler=args.scheduler)
    result = write_outputs(rows, scenario, out, wall, scenario.workers)
    print(markdown(result['summary'], scenario))
    sim = result['meta']['sim_time_s']
    names = ', '.join(sorted(os.path.basename(p) for p in result['paths'].values()))
    print(f"{len(rows)} results ({result['meta']['runs_executed']} runs executed), "
          f'{sim:.0f} simulated s in {wall:.1f} s wall '
          f'({sim / wall:.0f}x real time, {scenario.workers} workers); '
          f'outputs in {out}/ ({names})')
    return 0


def _replay(args) -> int:
    scenario = scen.load(args.scenario, {'duration': args.duration, 'dt': args.dt,
                                         'plan_rate': args.plan_rate})
    trace: list = []
    comm = scen.parse_range(args.comm_range)
    result = run_once(scenario, args.strategy, comm, args.seed, trace=trace)
    print(json.dumps(result.as_row()))
    if args.trace:
        with open(args.trace, 'w', encoding='utf-8') as handle:
            for item in trace:
                handle.write(json.dumps({k: (v.tolist() if hasattr(v, 'tolist') else v)
                                         for k, v in item.items()}) + '\n')
    return 0


def _report(args) -> int:
    scenario = scen.load(os.path.join(args.out_dir, 'scenario.yaml'))
    rows = read_rows(os.path.join(args.out_dir, 'runs.csv'))
    meta_path = os.path.join(args.out_dir, 'meta.json')
    meta = {}
    if os.path.exists(meta_path):
        with open(meta_path, encoding='utf-8') as handle:
            meta = json.load(handle)
    result = write_outputs(rows, scenario, args.out_dir, meta.get('wall_time_s', 0.0),
                           meta.get('workers', scenario.workers))
    if meta:  # keep the measurements of the original sweep
        with open(meta_path, 'w', encoding='utf-8') as handle:
            json.dump(meta, handle, indent=2)
    print(markdown(result['summary'], scenario) + '\n' + paired(rows, scenario))
    return 0


def _list() -> int:
    for path in sorted(glob.glob(os.path.join(scen.SOURCE_DIR, '*.yaml'))):
        data = scen.load(path)
        print(f'{os.path.splitext(os.path.basename(path))[0]:16s} {data.description}')
    return 0


def main(argv: Optional[list] = None) -> int:
    """Parse the command line and run one sub-command."""
    parser = argparse.ArgumentParser(prog='experiment', description=__doc__.splitlines()[1],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog='\n'.join(__doc__.splitlines()[2:]))
    sub = parser.add_subparsers(dest='command', required=True)

    def sweep_options(p):
        p.add_argument('--runs', type=int, help='runs per strategy and range')
        p.add_argument('--duration', type=float, help='simulated seconds per run')
        p.add_argument('--workers', type=int, help='worker processes (default: scenario)')
        p.add_argument('--seed', type=int, help='seed of run 0 (run i: seed + i)')
        p.add_argument('--plan-rate', type=float, help='planning rate, Hz')
        p.add_argument('--dt', type=float, help='world step, s')
        p.add_argument('--strategies', nargs='+', help='subset of the strategies')
        p.add_argument('--comm-ranges', nargs='+', help="ranges in m ('inf' = unlimited)")
        p.add_argument('--out', help='output directory (default output/<name>)')
        p.add_argument('--quiet', action='store_true', help='no progress bar')
        p.add_argument('--scheduler', metavar='ADDRESS',
                       help="run on the dask.distributed scheduler at ADDRESS ('local': a "
                            'LocalCluster of --workers processes); see experiments/cluster.py')

    p_fig3 = sub.add_parser('fig3', help="the paper's Section 4.1 study (Figure 3)")
    sweep_options(p_fig3)
    p_run = sub.add_parser('run', help='run a scenario YAML file (or a packaged name)')
    p_run.add_argument('scenario')
    sweep_options(p_run)
    p_replay = sub.add_parser('replay', help='re-run one run of a scenario by its seed')
    p_replay.add_argument('scenario')
    p_replay.add_argument('--strategy', required=True)
    p_replay.add_argument('--comm-range', required=True, help="m, or 'inf'")
    p_replay.add_argument('--seed', type=int, required=True)
    p_replay.add_argument('--duration', type=float)
    p_replay.add_argument('--dt', type=float)
    p_replay.add_argument('--plan-rate', type=float)
    p_replay.add_argument('--trace', help='write one JSON line per plan period here')
    p_report = sub.add_parser('report', help='re-write summary and plot from a runs.csv')
    p_report.add_argument('out_dir', help='output directory of a sweep')
    sub.add_parser('list', help='list the packaged scenarios')
    args = parser.parse_args(argv)
    try:
        if args.command == 'fig3':
            return _sweep('fig3', args)
        if args.command == 'run':
            return _sweep(args.scenario, args)
        if args.command == 'replay':
            return _replay(args)
        if args.command == 'report':
            return _report(args)
        return _list()
    except (ValueError, FileNotFoundError) as error:
        print(f'experiment: {error}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
