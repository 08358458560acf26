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

"""Sweeps on dask.distributed (a LocalCluster): the same rows as the local process pool."""

import pytest
from region_tracking.experiments import cli, scenario as scen
from region_tracking.experiments.sweep import run_sweep

pytest.importorskip('distributed')

#: Everything of a row but the wall time (which differs between any two runs).
COMPARED = ('scenario', 'strategy', 'comm_range', 'run', 'seed', 'observation', 'sim_time',
            'plans', 'exploring', 'isolated', 'overlap', 'reused_from')


def _scenario():
    return scen.load('fig3', {'runs': 2, 'duration': 20.0, 'workers': 2,
                              'strategies': ['global_max', 'cog_following'],
                              'comm_ranges': ['10', 'inf']})


def test_local_cluster_gives_the_pool_rows():
    """Same seeds, same rows, in the same order, on a LocalCluster as on the process pool."""
    pool_rows, _ = run_sweep(_scenario(), 2, progress=False)
    dask_rows, _ = run_sweep(_scenario(), 2, progress=False, scheduler='local')
    assert len(dask_rows) == len(pool_rows) == 8
    for a, b in zip(pool_rows, dask_rows):
        assert {k: a.get(k) for k in COMPARED} == {k: b.get(k) for k in COMPARED}


def test_cli_scheduler_option(tmp_path):
    """The experiment run --scheduler local command writes the usual outputs."""
    out = tmp_path / 'out'
    assert cli.main(['run', 'fig3', '--runs', '1', '--duration', '10', '--workers', '1',
                     '--strategies', 'cog_following', '--comm-ranges', 'inf', '--quiet',
                     '--out', str(out), '--scheduler', 'local']) == 0
    assert (out / 'runs.csv').exists() and (out / 'summary.md').exists()
