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

import csv
import os
import shlex
import signal
import socket
import subprocess
import sys

import pytest
from region_tracking.experiments import cli, scenario as scen
from region_tracking.experiments.sweep import run_sweep

pytest.importorskip('distributed')

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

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


def _recipe() -> list[str]:
    """Return the command lines of docs/performance.md's "Sweeps on a cluster" block."""
    with open(os.path.join(ROOT, 'docs', 'performance.md'), encoding='utf-8') as handle:
        text = handle.read()
    section = text[text.index('## Sweeps on a cluster'):]
    block = section[section.index('\n    # on the scheduler machine and'):]
    lines = []
    for line in block.splitlines()[1:]:
        if not line.startswith('    '):
            break
        command = line.strip()
        if command and not command.startswith('#'):
            lines.append(command.split('  #')[0].strip())
    return lines


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(('127.0.0.1', 0))
        return sock.getsockname()[1]


def _start(command: str, env: dict, cwd: str, log: str) -> subprocess.Popen:
    args = shlex.split(command)
    if args[0] == 'dask':          # the venv's dask, as the recipe's PATH would have it
        args[0] = os.path.join(os.path.dirname(sys.executable), 'dask')
    elif args[0] == 'python':
        args[0] = sys.executable
    handle = open(log, 'w', encoding='utf-8')
    return subprocess.Popen(args, cwd=cwd, env=env, stdout=handle, stderr=subprocess.STDOUT,
                            start_new_session=True)


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)


def test_the_documented_cluster_recipe_runs_as_written(tmp_path):
    """Scheduler and worker as separate processes from docs/performance.md; same rows."""
    lines = _recipe()
    export = next(line for line in lines if line.startswith('export PYTHONPATH='))
    scheduler = next(line for line in lines if line.startswith('dask scheduler'))
    worker = next(line for line in lines if line.startswith('dask worker'))
    sweep = next(line for line in lines if '--scheduler tcp://' in line)
    port, dashboard = _free_port(), _free_port()

    def concrete(line: str) -> str:
        return (line.replace('/path/to/region_tracking', ROOT).replace('8786', str(port))
                .replace(':8787', f'127.0.0.1:{dashboard}')
                .replace('<scheduler-host>', '127.0.0.1').replace('--nworkers 4',
                                                                  '--nworkers 1'))

    # nothing of the package in the working directory: only the recipe's PYTHONPATH finds it
    env = {k: v for k, v in os.environ.items() if k != 'PYTHONPATH'}
    env['PYTHONPATH'] = concrete(export.split('=', 1)[1].split()[0])
    env['DASK_DISTRIBUTED__WORKER__DAEMON'] = 'False'
    away = str(tmp_path / 'elsewhere')
    os.makedirs(away)
    procs = []
    try:
        procs.append(_start(concrete(scheduler), env, away, str(tmp_path / 'scheduler.log')))
        procs.append(_start(concrete(worker), env, away, str(tmp_path / 'worker.log')))
        out = tmp_path / 'out'
        command = concrete(sweep).replace('--out output/fig3', f'--out {out}') + (
            ' --runs 2 --duration 20 --strategies global_max cog_following --comm-ranges 10 inf'
            ' --quiet')
        result = subprocess.run(shlex.split(command.replace('python', sys.executable, 1)),
                                cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
        logs = ''.join(open(tmp_path / f'{n}.log', encoding='utf-8').read()[-2000:]
                       for n in ('scheduler', 'worker'))
        assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:] + logs
        assert 'deserialization' not in logs, logs
    finally:
        for proc in reversed(procs):
            _stop(proc)
    with open(out / 'runs.csv', encoding='utf-8') as handle:
        dask_rows = list(csv.DictReader(handle))
    pool_rows, _ = run_sweep(_scenario(), 2, progress=False)
    assert len(dask_rows) == len(pool_rows) == 8
    for a, b in zip(pool_rows, dask_rows):
        assert {k: str(a.get(k)) for k in COMPARED} == {k: b.get(k) for k in COMPARED}
