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
The machine's speed now: two fixed workloads that no code of the project touches.

CPU-time benchmarks (a robot's % of a core, ms per plan, a sweep's CPU s) scale with the
speed of the core they ran on, and on a shared or virtual machine that speed changes from
day to day (on 2026-12-18 the 50 x 50 m plan measured 0.19-0.21 ms on 2026-12-15 took
0.52-0.61 ms with the same code, at load average below 1). These two rows let numbers taken
on different days be compared: a pure-Python loop (the interpreter: executors, callbacks,
message conversion) and a numpy matrix product (the planner's densities), CPU time, best of
five. run_all.py measures them before and after the other benchmarks (meta in results.json).

    python benchmarks/bench_machine.py
"""

import sys
import time

import numpy as np

REPEATS = 5


def python_loop_ms() -> float:
    """Return the CPU ms of a fixed pure-Python loop (best of REPEATS)."""
    best = float('inf')
    for _ in range(REPEATS):
        start = time.process_time()
        total = 0
        for i in range(500_000):
            total += i * i
        best = min(best, time.process_time() - start)
    return 1e3 * best


def numpy_product_ms() -> float:
    """Return the CPU ms of a fixed 400 x 400 float64 matrix product (best of REPEATS)."""
    rng = np.random.default_rng(0)
    a, b = rng.random((400, 400)), rng.random((400, 400))
    best = float('inf')
    for _ in range(REPEATS):
        start = time.process_time()
        for _ in range(10):
            a @ b
        best = min(best, time.process_time() - start)
    return 1e3 * best


def reference() -> dict:
    """Return both reference times, ms."""
    return {'python_loop_ms': python_loop_ms(), 'numpy_product_ms': numpy_product_ms()}


def run() -> list:
    """Return the two reference rows."""
    ref = reference()
    note = 'CPU time, best of 5; compare benchmark numbers of different days by these'
    return [
        {'name': 'reference: pure-Python loop (500k multiply-adds)',
         'value': ref['python_loop_ms'], 'unit': 'ms', 'goal': '', 'met': None, 'note': note},
        {'name': 'reference: numpy 400 x 400 matrix product x 10',
         'value': ref['numpy_product_ms'], 'unit': 'ms', 'goal': '', 'met': None,
         'note': note},
    ]


if __name__ == '__main__':
    for row in run():
        print(f"{row['name']}: {row['value']:.1f} {row['unit']}")
    sys.exit(0)
