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
Sweeps on dask.distributed against the local process pool, 2 workers each, same sweep.

A fig3 subset (Global Max and Local Gradient at 10 m and unlimited, 4 runs of 600 s each:
16 runs) three ways in one run: the local pool (baseline), a dask LocalCluster started
beforehand and reached by its address (as a remote cluster is), both twice, interleaved,
best of each; and once `--scheduler local` (which includes starting the LocalCluster).
Overhead = wall time / the pool's - 1; the rows must be identical (checked).

    python benchmarks/run_all.py --only cluster
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

WORKERS = 2
REPEATS = 2
COMPARED = ('strategy', 'comm_range', 'run', 'seed', 'observation', 'plans')


def _scenario():
    from region_tracking.experiments import scenario as scen
    return scen.load('fig3', {'runs': 4, 'workers': WORKERS,
                              'strategies': ['global_max', 'local_gradient'],
                              'comm_ranges': ['10', 'inf']})


def _timed(scheduler=None):
    from region_tracking.experiments.sweep import run_sweep
    cpu0 = os.times()
    rows, wall = run_sweep(_scenario(), WORKERS, progress=False, scheduler=scheduler)
    cpu1 = os.times()
    children = (cpu1.children_user + cpu1.children_system
                - cpu0.children_user - cpu0.children_system)
    return rows, wall, children


def run() -> list:
    """Return the rows: wall time per way and the overheads against the pool."""
    from dask.distributed import LocalCluster
    pool_walls, remote_walls = [], []
    cluster = LocalCluster(n_workers=WORKERS, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    try:
        for _ in range(REPEATS):        # interleaved, best of each: load swings cancel out
            pool_rows, wall, _ = _timed()
            pool_walls.append(wall)
            remote_rows, wall, _ = _timed(cluster.scheduler_address)
            remote_walls.append(wall)
    finally:
        cluster.close()
    local_rows, local_wall, _ = _timed('local')
    same = all([{k: a[k] for k in COMPARED} == {k: b[k] for k in COMPARED}
                for a, b in zip(pool_rows, other)] and len(other) == len(pool_rows)
               for other in (remote_rows, local_rows))
    pool_wall, remote_wall = min(pool_walls), min(remote_walls)
    load = os.getloadavg()[0]
    note = (f'{len(pool_rows)} rows, identical to the pool: {same}; best of {REPEATS} '
            f'interleaved (pool {", ".join(f"{w:.1f}" for w in pool_walls)} s, dask '
            f'{", ".join(f"{w:.1f}" for w in remote_walls)} s); {os.cpu_count()} CPUs, '
            f'load average {load:.1f} (shared machine: wall times are noisy)')
    over_remote = remote_wall / pool_wall - 1.0
    over_local = local_wall / pool_wall - 1.0
    return [
        {'name': 'sweep wall time, local process pool (2 workers)', 'value': pool_wall,
         'unit': 's', 'goal': '', 'met': None, 'note': note},
        {'name': 'sweep wall time, dask cluster by address (2 workers)', 'value': remote_wall,
         'unit': 's', 'goal': '', 'met': None, 'note': note},
        {'name': 'dask overhead vs the pool, cluster by address', 'value': 100.0 * over_remote,
         'unit': '%', 'goal': '< 10 %', 'met': bool(over_remote < 0.10 and same),
         'note': note},
        {'name': 'dask overhead vs the pool, --scheduler local (with cluster start)',
         'value': 100.0 * over_local, 'unit': '%', 'goal': '', 'met': None,
         'note': f'wall {local_wall:.1f} s, once, includes starting the LocalCluster; {note}'},
    ]


if __name__ == '__main__':
    for row in run():
        print(row)
