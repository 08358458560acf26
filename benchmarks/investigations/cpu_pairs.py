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
CPU per robot process of several versions of the code, measured at the same time.

This machine's CPU time per unit of work changes by a third from one minute to the next, so
two bench_team runs one after the other compare the machine as much as the code. This runs
the 3-robot sim team of bench_team (12 targets, 1x, sim time) once per git revision, all at
once on separate DDS domains, and measures every robot process over the same window:

    python benchmarks/investigations/cpu_pairs.py [--rounds 3] [--window 40] REV [REV ...]

Each REV (a commit, a branch, or `.` for the working tree) is exported to a temporary
directory (`git archive`) and run from there with PYTHONPATH pointing at it. Prints one line
per round and appends the rounds as JSON lines to benchmarks/results/cpu_pairs.json.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BENCHMARKS = os.path.dirname(HERE)
ROOT = os.path.dirname(BENCHMARKS)
sys.path.insert(0, os.path.join(ROOT, 'test'))
sys.path.insert(0, ROOT)
sys.path.insert(0, BENCHMARKS)

from bench_robot import cpu_seconds as _cpu_seconds  # noqa: E402 - one /proc CPU reader

RESULTS = os.path.join(BENCHMARKS, 'results', 'cpu_pairs.json')
WARMUP = 6.0   # s after every robot planned


def export(rev: str, into: str) -> str:
    """Write the tree of rev (or, for '.', the working tree's tracked files) into a dir."""
    os.makedirs(into)
    if rev == '.':
        files = subprocess.run(['git', 'ls-files', '-co', '--exclude-standard'], cwd=ROOT,
                               check=True, capture_output=True, text=True).stdout.split()
        for name in files:
            source = os.path.join(ROOT, name)
            if os.path.isfile(source):
                os.makedirs(os.path.dirname(os.path.join(into, name)), exist_ok=True)
                shutil.copy2(source, os.path.join(into, name))
        return into
    archive = subprocess.run(['git', 'archive', rev], cwd=ROOT, check=True,
                             capture_output=True).stdout
    subprocess.run(['tar', 'xf', '-', '-C', into], input=archive, check=True)
    return into


def measure_round(trees: list[str], window: float) -> list[dict]:
    """Run one team per tree at the same time; return each tree's CPU row."""
    from ros_harness import RosEnv
    from region_tracking.tools.sim_team import robot_command, robot_names, sim_command
    names = robot_names(3)
    envs, groups = [], []
    try:
        for tree in trees:
            env = RosEnv()
            env.env['PYTHONPATH'] = tree
            # `python -m` puts the working directory first on sys.path, before PYTHONPATH:
            # without this, every team ran the checkout this script was started from.
            env.env['PYTHONSAFEPATH'] = '1'
            envs.append(env)
            sim = env.start(sim_command(names, 12, 0, 1.0), name='sim')
            groups.append([env.start(robot_command(n, 'global_max'), name=n) for n in names]
                          + [sim])
        for group in groups:
            for robot in group[:-1]:
                robot.wait_for(r'goal \(', timeout=180)
        time.sleep(WARMUP)
        before = [[_cpu_seconds(p.popen.pid) for p in group] for group in groups]
        start = time.monotonic()
        time.sleep(window)
        wall = time.monotonic() - start
        after = [[_cpu_seconds(p.popen.pid) for p in group] for group in groups]
    finally:
        for env in envs:
            env.close()
    rows = []
    for b, a in zip(before, after):
        usage = [100.0 * (y - x) / wall for x, y in zip(b, a)]
        rows.append({'robots': usage[:-1], 'mean': statistics.mean(usage[:-1]),
                     'sim_world': usage[-1]})
    return rows


def main() -> int:
    """Export the revisions, run the rounds, print and record them."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('revs', nargs='+', help="git revisions ('.' = working tree)")
    parser.add_argument('--rounds', type=int, default=3)
    parser.add_argument('--window', type=float, default=40.0, help='measured window, s')
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix='rt_cpu_pairs_')
    try:
        trees = [export(rev, os.path.join(work, str(i))) for i, rev in enumerate(args.revs)]
        commits = [rev if rev == '.' else subprocess.run(
            ['git', 'rev-parse', '--short', rev], cwd=ROOT, check=True, capture_output=True,
            text=True).stdout.strip() for rev in args.revs]
        for number in range(1, args.rounds + 1):
            rows = measure_round(trees, args.window)
            load = os.getloadavg()[0]
            print(f'round {number}: ' + ' | '.join(
                f'{c} {r["mean"]:.2f} % ({", ".join(f"{u:.1f}" for u in r["robots"])}), '
                f'sim_world {r["sim_world"]:.1f} %' for c, r in zip(commits, rows))
                + f' | load {load:.1f}', flush=True)
            with open(RESULTS, 'a', encoding='utf-8') as out:
                out.write(json.dumps({
                    'date': datetime.datetime.now(datetime.timezone.utc).isoformat(
                        timespec='seconds'),
                    'round': number, 'window_s': args.window, 'load': load,
                    'cpus': os.cpu_count(),
                    'runs': [dict(rev=c, **r) for c, r in zip(commits, rows)]}) + '\n')
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
