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

"""Experiments: scenarios, single runs, sweeps and the experiment command (no DDS)."""

import csv
import json
import math
import os

import numpy as np
import pytest
from region_tracking.core.metrics import observed_mask
from region_tracking.experiments import cli, scenario as scen
from region_tracking.experiments.runner import build_world, run_once
from region_tracking.experiments.sweep import jobs, run_sweep, summarise, write_outputs
import yaml


def small(**changes):
    base = {'name': 'small', 'runs': 2, 'duration': 30.0, 'comm_ranges': ['inf', 8],
            'strategies': ['global_max', 'cog_following'], 'workers': 1}
    base.update(changes)
    return scen.Scenario(**base)


def test_fig3_scenario_is_the_papers_study():
    s = scen.load('fig3')
    assert s.world_config().bounds == (0.0, 0.0, 50.0, 50.0)
    assert s.planner_config('global_max', math.inf).grid_resolution == 1.0
    assert (s.robots, s.targets, s.runs, s.duration) == (3, 12, 10, 600.0)
    assert s.sensor_model().max_range == 8.0 and s.sensor_model().noise_std == 0.0
    assert s.comm_ranges == [math.inf, 48, 40, 32, 24, 16, 8]
    assert set(s.strategies) == {'global_max', 'local_gradient', 'cog_following'}
    assert s.planner_config('local_gradient', 8.0).comm_range == 8.0
    assert s.planner_config('local_gradient', math.inf).comm_range == -1.0
    assert len(jobs(s)) == 210 and s.seeds() == list(range(1000, 1010))


def test_bad_scenarios_are_refused(tmp_path):
    with pytest.raises(ValueError, match='unknown'):
        scen.Scenario(world={'size': 3})
    with pytest.raises(ValueError):
        scen.Scenario(strategies=['nearest'])
    with pytest.raises(ValueError):
        scen.Scenario(comm_ranges=[0])
    with pytest.raises(ValueError, match='set by the sweep'):
        scen.Scenario(planner={'comm_range': 5.0})
    path = tmp_path / 'typo.yaml'
    path.write_text(yaml.safe_dump({'robot': 3}))
    with pytest.raises(ValueError, match='unknown'):
        scen.load(str(path))
    assert cli.main(['run', str(path), '--quiet']) == 2
    with pytest.raises(FileNotFoundError):
        scen.load('no_such_scenario')
    assert scen.parse_range('inf') == math.inf and scen.parse_range(-1) == math.inf


def test_run_is_deterministic_and_targets_do_not_depend_on_the_strategy():
    s = small()
    a_trace, b_trace, c_trace = [], [], []
    a = run_once(s, 'global_max', math.inf, 7, trace=a_trace)
    b = run_once(s, 'global_max', math.inf, 7, trace=b_trace)
    run_once(s, 'cog_following', math.inf, 7, trace=c_trace)
    assert a.observation == b.observation
    assert 0.0 <= a.observation <= 100.0
    assert a.plans == 3 * 30 and a.sim_time == pytest.approx(30.0)
    for x, y in zip(a_trace, c_trace):
        assert np.array_equal(x['targets'], y['targets'])
    assert not all(np.array_equal(x['robots'], y['robots']) for x, y in zip(a_trace, c_trace))
    for item in a_trace:
        seen = observed_mask(item['robots'][:, :2], item['targets'], 8.0)
        assert item['observed'] == int(seen.sum())


def test_planner_drives_the_robot_to_a_lone_still_target():
    # a sensor that sees the whole world: the planner knows the target from the start
    s = small(robots=1, targets=1, duration=150.0, world={'target_speed': 0.0},
              sensor={'max_range': 80.0})
    for strategy in ('global_max', 'local_gradient', 'cog_following'):
        trace = []
        result = run_once(s, strategy, math.inf, 3, trace=trace)
        target = trace[0]['targets'][0]
        end = trace[-1]['robots'][0]
        assert math.hypot(*(end[:2] - target)) < 1.5, strategy
        assert result.observation == 100.0 and result.exploring == 0.0


def test_sweep_outputs_and_replay_reproduce_every_run(tmp_path):
    s = small(workers=2)
    rows, wall = run_sweep(s, progress=False)
    assert len(rows) == 2 * 2 * 2 and wall > 0.0
    out = write_outputs(rows, s, str(tmp_path), wall, 2)
    with open(tmp_path / 'runs.csv', encoding='utf-8') as handle:
        table = list(csv.DictReader(handle))
    assert {r['seed'] for r in table} == {'1000', '1001'}
    for name in ('summary.csv', 'summary.md', 'scenario.yaml', 'meta.json', 'small.png'):
        assert (tmp_path / name).stat().st_size > 0, name
    md = (tmp_path / 'summary.md').read_text()
    assert '| Global Max |' in md and '| COG Following |' in md and 'unlimited' in md
    assert '| change from inf | 8 m |' in md
    summary = summarise(rows, s)
    assert len(summary) == 4 and all(r['runs'] == 2 for r in summary)
    assert out['meta']['runs'] == 8
    # the written scenario reads back, and each row replays to the same value
    again = scen.load(str(tmp_path / 'scenario.yaml'))
    for row in table[:3]:
        replay = run_once(again, row['strategy'], scen.parse_range(row['comm_range']),
                          int(row['seed']))
        assert replay.observation == pytest.approx(float(row['observation']), abs=1e-9)
    in_process, _ = run_sweep(small(workers=1), progress=False)
    assert [r['observation'] for r in in_process] == [r['observation'] for r in rows]
    # report re-writes the same summary from runs.csv alone
    (tmp_path / 'summary.md').unlink()
    assert cli.main(['report', str(tmp_path)]) == 0
    assert (tmp_path / 'summary.md').read_text() == md


def test_cli_run_and_replay(tmp_path, capsys):
    path = tmp_path / 'mine.yaml'
    scen.dump(small(duration=10.0, strategies=['local_gradient'], comm_ranges=[16]), str(path))
    out = tmp_path / 'out'
    assert cli.main(['run', str(path), '--out', str(out), '--quiet', '--runs', '1']) == 0
    text = capsys.readouterr().out
    assert '| Local Gradient |' in text and '16 m' in text
    with open(out / 'runs.csv', encoding='utf-8') as handle:
        (row,) = list(csv.DictReader(handle))
    trace = tmp_path / 'trace.jsonl'
    assert cli.main(['replay', str(path), '--strategy', 'local_gradient', '--comm-range', '16',
                     '--seed', row['seed'], '--trace', str(trace)]) == 0
    replay = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert replay['observation'] == pytest.approx(float(row['observation']))
    assert len(trace.read_text().splitlines()) == 10
    assert os.path.exists(out / 'small.png')


def test_world_of_a_scenario_has_its_robots_and_targets():
    world = build_world(small(robots=4, targets=5), seed=1)
    assert world.robot_names == ['robot1', 'robot2', 'robot3', 'robot4']
    assert len(world.target_ids) == 5


def test_track_memory_keeps_lost_targets_for_a_while():
    from region_tracking.experiments.runner import _remembered
    memory = {}
    ids = np.array([0, 1])
    robot = np.array([0.0, 0.0])
    seen = _remembered(memory, ids, np.array([[3.0, 0.0], [20.0, 0.0]]), robot, 8.0, 0.0, 5.0)
    assert seen.tolist() == [[3.0, 0.0]]
    # target 0 walked out of view: still reported where it was last seen, until 5 s passed
    seen = _remembered(memory, ids, np.array([[9.0, 0.0], [20.0, 0.0]]), robot, 8.0, 4.0, 5.0)
    assert seen.tolist() == [[3.0, 0.0]]
    seen = _remembered(memory, ids, np.array([[9.0, 0.0], [20.0, 0.0]]), robot, 8.0, 5.5, 5.0)
    assert seen.shape == (0, 2)
    with pytest.raises(ValueError, match='perfect sensor'):
        small(track_memory=5.0, sensor={'max_range': 8.0, 'noise_std': 0.1})
    result = run_once(small(track_memory=20.0), 'global_max', 8.0, 1)
    assert 0.0 <= result.observation <= 100.0


def test_isolation_and_overlap_diagnostics():
    from region_tracking.experiments.runner import _isolated, _overlap
    robots = np.array([[0.0, 0.0], [5.0, 0.0], [30.0, 0.0]])
    assert _isolated(robots, 8.0) == pytest.approx(1.0 / 3.0)
    assert _isolated(robots, math.inf) == 0.0
    targets = np.array([[2.5, 0.0], [30.0, 1.0], [100.0, 0.0]])
    assert _overlap(robots, targets, 8.0) == pytest.approx(1.0 / 3.0)
    alone = run_once(small(robots=1), 'global_max', 8.0, 2)
    assert alone.isolated == 1.0 and alone.overlap == 0.0
    # robots and targets all in one spot: nobody isolated, every target seen by all
    crowd = small(world={'bounds': [0.0, 0.0, 3.0, 3.0], 'target_speed': 0.0})
    together = run_once(crowd, 'global_max', 8.0, 2)
    assert together.isolated == 0.0 and together.overlap == 1.0


def test_range_free_strategies_are_run_once_and_reused_exactly():
    reused, _ = run_sweep(small(strategies=['cog_following'], comm_ranges=['inf', 16, 8]),
                          progress=False)
    full, _ = run_sweep(small(strategies=['cog_following'], comm_ranges=['inf', 16, 8],
                              reuse_range_free=False), progress=False)
    assert [r['observation'] for r in reused] == [r['observation'] for r in full]
    assert [r['comm_range'] for r in reused] == [r['comm_range'] for r in full]
    copies = [r for r in reused if r['reused_from']]
    assert len(copies) == 2 * 2 and {r['reused_from'] for r in copies} == {'inf'}
    assert not any(r['reused_from'] for r in full)
    with pytest.raises(ValueError, match='reuse_range_free'):
        small(reuse_range_free='yes')
