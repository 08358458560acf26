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

"""The radio model (sim/radio.py): loss, delay, jitter, FIFO links, partitions that heal."""

import pytest
from region_tracking.experiments import scenario as scenarios
from region_tracking.experiments.runner import run_once
from region_tracking.sim.radio import parse_radio, Partition, Radio, RadioConfig


def test_perfect_radio_delivers_everything_at_once():
    radio = Radio()
    assert radio.config.perfect
    for i in range(10):
        assert radio.send('a', 'b', float(i), i) == float(i)
    assert [p for _, _, p in radio.receive('b', 9.0)] == list(range(10))
    assert radio.receive('a', 100.0) == [] and radio.in_flight() == 0


def test_loss_rate_and_delay_with_jitter_keep_order():
    radio = Radio(RadioConfig(loss=0.3, delay=0.5, jitter=0.2), seed=4)
    arrivals = [radio.send('a', 'b', i * 0.1, i) for i in range(5000)]
    lost = sum(a is None for a in arrivals)
    assert 0.27 < lost / 5000 < 0.33
    kept = [(a, i) for i, a in enumerate(arrivals) if a is not None]
    assert all(a >= i * 0.1 + 0.5 for a, i in kept)
    assert [a for a, _ in kept] == sorted(a for a, _ in kept)       # FIFO per link
    got = radio.receive('b', 1e9)
    assert [p for _, _, p in got] == [i for _, i in kept]
    assert radio.sent == 5000 and radio.lost == lost and radio.delivered == len(kept)


def test_partition_separates_groups_then_heals():
    part = Partition(10.0, 20.0, (('r1',), ('r2', 'r3')))
    radio = Radio(RadioConfig(partitions=(part,)))
    assert radio.send('r1', 'r2', 9.9, 'before') == 9.9
    assert radio.send('r1', 'r2', 15.0, 'x') is None
    assert radio.send('r2', 'r3', 15.0, 'y') == 15.0          # same group
    assert radio.send('r4', 'r2', 15.0, 'z') is None          # in no group: alone
    assert radio.send('r1', 'r2', 20.0, 'healed') == 20.0
    assert radio.partitioned == 2
    with pytest.raises(ValueError):
        Partition(5.0, 5.0, ())
    with pytest.raises(ValueError):
        Partition(0.0, 1.0, (('a',), ('a', 'b')))


def test_parse_radio():
    cfg = parse_radio('loss=0.3 delay=0.5; jitter=0.1 partition=60:120:robot1,robot2|robot3')
    assert (cfg.loss, cfg.delay, cfg.jitter) == (0.3, 0.5, 0.1)
    assert cfg.partitions[0].groups == (('robot1', 'robot2'), ('robot3',))
    assert parse_radio('').perfect
    for bad in ('loss=2', 'delay=-1', 'noise=1', 'loss'):
        with pytest.raises(ValueError):
            parse_radio(bad)


def test_batch_experiment_through_the_radio():
    scenario = scenarios.load('fig3', {'duration': 120.0})
    perfect = run_once(scenario, 'global_max', float('inf'), 7, radio=Radio()).observation
    plain = run_once(scenario, 'global_max', float('inf'), 7).observation
    assert perfect == pytest.approx(plain)                    # a perfect radio changes nothing
    radio = Radio(RadioConfig(loss=0.5, delay=2.0, jitter=0.5), seed=7)
    lossy = run_once(scenario, 'global_max', float('inf'), 7, radio=radio).observation
    assert radio.lost > 0 and radio.delivered > 0
    assert 0.0 < lossy <= 100.0
    silent = Radio(RadioConfig(loss=1.0), seed=7)
    run_once(scenario, 'global_max', float('inf'), 7, radio=silent)
    assert silent.delivered == 0 and silent.lost == silent.sent > 0
