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

"""The goal-table runner: paired rows per seed, resumable, the bound on the first seeds."""

import math
import os

from region_tracking.experiments import goals, scenario as scen
from region_tracking.experiments.runner import run_once


def _block(out, bound_runs=None):
    scenario = scen.load('fig3', {'duration': 20.0})
    return scenario, goals.run_block(scenario, [5, 6], [math.inf, 8.0], 'horizon_cover',
                                     ['global_max'], str(out), True, bound_runs)


def test_a_block_holds_every_run_once_and_resumes_without_rerunning(tmp_path):
    scenario, rows = _block(tmp_path, bound_runs=1)
    keys = sorted((r['strategy'], r['comm_range'], int(r['seed'])) for r in rows)
    # both strategies at both ranges on both seeds; the bound on the first seed only
    assert len(keys) == 2 * 2 * 2 + 1 and len(set(keys)) == len(keys)
    assert [k for k in keys if k[0] == 'upper_bound'] == [('upper_bound', 'inf', 5)]
    with open(tmp_path / 'runs.csv', encoding='utf-8') as handle:
        before = handle.read()
    _, again = _block(tmp_path, bound_runs=1)
    with open(tmp_path / 'runs.csv', encoding='utf-8') as handle:
        assert handle.read() == before                   # nothing run twice
    assert len(again) == len(rows)
    # a row is the run itself, and the candidate carries the knowledge diagnostic
    hc = [r for r in rows if r['strategy'] == 'horizon_cover' and r['comm_range'] == '8']
    assert float(hc[0]['observation']) == round(
        run_once(scenario, 'horizon_cover', 8.0, int(hc[0]['seed'])).observation, 4)
    assert all(0.0 <= float(r['observed']) <= float(r['known']) <= 100.0 for r in hc)
    assert all(r['known'] == '' for r in rows if r['strategy'] != 'horizon_cover')


def test_the_table_pairs_the_seeds_and_reports_the_bound_ratio(tmp_path):
    _, rows = _block(tmp_path)
    text = open(os.path.join(tmp_path, 'table.md'), encoding='utf-8').read()
    lines = [line for line in text.splitlines() if line.startswith('| ')]
    assert lines[0].startswith('| radio range | seeds | bound | horizon_cover | global_max')
    assert [line.split(' | ')[0] for line in lines[1:]] == ['| unlimited', '| 8 m']
    hc = [float(r['observation']) for r in rows
          if r['strategy'] == 'horizon_cover' and r['comm_range'] == 'inf']
    gm = [float(r['observation']) for r in rows
          if r['strategy'] == 'global_max' and r['comm_range'] == 'inf']
    cells = lines[1].split(' | ')
    assert cells[1] == '5..6 (2)'
    assert cells[5].startswith(f'{sum(hc) / 2 - sum(gm) / 2:+.1f} ± ')
    assert cells[6] == f'{sum(hc) / sum(gm):.3f}'


def test_the_league_pairs_every_strategy_and_reuses_a_silent_one(tmp_path):
    scenario = scen.load('fig3', {'duration': 20.0})
    rows = goals.run_block(scenario, [5, 6], [math.inf, 8.0], 'horizon_cover',
                           ['global_max', 'cog_following'], str(tmp_path), False)
    cog = {r['comm_range']: r for r in rows
           if r['strategy'] == 'cog_following' and r['seed'] == '5'}
    assert cog['8']['observation'] == cog['inf']['observation']      # one run, both ranges
    assert float(cog['8']['wall_time']) == 0.0
    text = goals.league(rows, [math.inf, 8.0], 'horizon_cover', ['global_max', 'cog_following'])
    lines = [line for line in text.splitlines() if line.startswith('| ')]
    verdicts = [line for line in lines if '**verdict**' in line]
    assert len(verdicts) == 2 and all('of 2' in line for line in verdicts)
    hc = [float(r['observation']) for r in rows
          if r['strategy'] == 'horizon_cover' and r['comm_range'] == '8']
    gm = [float(r['observation']) for r in rows
          if r['strategy'] == 'global_max' and r['comm_range'] == '8']
    row = next(line for line in lines if '| global_max |' in line and lines.index(line) > 4)
    assert f'{(sum(hc) - sum(gm)) / 2:+.1f} ± ' in row
    assert f'{sum(hc) / sum(gm):.3f}' in row


def test_the_verdict_reads_a_block_and_names_the_best_other(tmp_path):
    from region_tracking.experiments import verdict
    out = str(tmp_path / 'block')
    goals.main(['fig3', '--seed', '5', '--runs', '2', '--duration', '10', '--comm-ranges',
                'inf', '--candidate', 'horizon_cover', '--baselines', 'global_max',
                'cog_following', '--no-bound', '--out', out])
    (row,) = verdict.cells(out)
    assert row['scenario'] == 'fig3' and row['seeds'] == 2 and row['of'] == 2
    assert row['best'] in ('global_max', 'cog_following') and 0 <= row['ahead'] <= 2
    assert 'fig3 | unlimited | 2 |' in verdict.markdown([row])
