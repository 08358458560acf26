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

"""The sim_team launcher's Observation runs in constant memory and equals Eq. 1 on a list."""

import sys

import numpy as np
from region_tracking.core.metrics import observation
from region_tracking.tools.sim_team import RunningObservation


def test_running_observation_equals_eq1_over_the_samples_since_start():
    rng = np.random.default_rng(3)
    times = np.cumsum(rng.uniform(0.1, 0.3, 400))
    counts = rng.integers(0, 6, 400)
    totals = rng.integers(0, 6, 400)
    start = float(times[50])
    running = RunningObservation()
    running.begin(start)
    for t, n, total in zip(times, counts, totals):
        running.add(float(t), int(n), int(total))
    rows = [(t, n, total) for t, n, total in zip(times, counts, totals)
            if t >= start and total > 0]
    durations = np.diff([t for t, _, _ in rows])
    expected = observation([n / total for _, n, total in rows[:-1]], durations)
    assert abs(running.value() - expected) < 1e-9


def test_running_observation_keeps_no_samples():
    running = RunningObservation()
    assert running.value() is None
    size = sys.getsizeof(running.__dict__)
    for i in range(100000):
        running.add(i * 0.2, i % 3, 4)
    assert sys.getsizeof(running.__dict__) == size
    assert not any(isinstance(v, (list, dict)) for v in vars(running).values())
    assert abs(running.value() - 100.0 * np.mean([i % 3 for i in range(99999)]) / 4) < 1e-6
