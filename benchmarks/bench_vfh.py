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
VFH+ step time for a 360-beam scan: certainty-grid update plus histograms and direction.

A robot drives through a random field of discs with the default parameters (31-cell
window); each control step folds one 360-beam scan into the grid and computes a command.
The goal is 5 ms per step (the navigator runs at 10 Hz, so that leaves 95 % of the period
to everything else on the robot's computer). Also measured: the 61-cell window (Player's
default) and the 50 m x 50 m obstacle raycast the sim laser uses.
"""

import math
import os
import statistics
import time

import numpy as np
from region_tracking.core.geometry import Pose2D
from region_tracking.core.vfh import VfhParams, VfhPlus
from region_tracking.sim.obstacles import random_circle_field

BEAMS = 360
GOAL_MS = 5.0


def _scans(steps: int = 300):
    """Return [(pose, ranges)] along a straight run through a random field."""
    world = random_circle_field(np.random.default_rng(1), 40, (0.0, -8.0, 30.0, 8.0),
                                (0.3, 1.0), keep_clear=[(0.0, 0.0, 1.5)], min_gap=1.6)
    angles = np.linspace(-math.pi, math.pi, BEAMS, endpoint=False)
    out = []
    for k in range(steps):
        pose = Pose2D(0.1 * k * 0.8, 0.5 * math.sin(0.05 * k), 0.1 * math.cos(0.03 * k))
        out.append((pose, world.raycast((pose.x, pose.y), pose.yaw, angles, 20.0)))
    return angles, out, world


def _time_steps(params: VfhParams, angles, scans):
    """Return per-step times (ms) of add_scan, compute, both, and both in CPU time."""
    nav = VfhPlus(params)
    nav.set_goal(40.0, 0.0, 0.0)
    t_scan, t_compute, t_step, t_cpu = [], [], [], []
    for k, (pose, ranges) in enumerate(scans):
        c0 = time.thread_time()
        t0 = time.perf_counter()
        nav.add_scan(pose, angles, ranges, 0.05, 20.0)
        t1 = time.perf_counter()
        nav.compute(pose, 0.8, 0.1 * k)
        t2 = time.perf_counter()
        t_cpu.append((time.thread_time() - c0) * 1e3)
        t_scan.append((t1 - t0) * 1e3)
        t_compute.append((t2 - t1) * 1e3)
        t_step.append((t2 - t0) * 1e3)
    return t_scan, t_compute, t_step, t_cpu


def _p95(values):
    return float(np.percentile(values, 95))


def run() -> list:
    """Measure and return the benchmark rows."""
    angles, scans, world = _scans()
    load = os.getloadavg()[0]
    note = f'{BEAMS} beams, 300 steps through 40 discs; load average {load:.1f}'
    _time_steps(VfhParams(), angles, scans[:20])                # warm-up
    t_scan, t_compute, t_step, t_cpu = _time_steps(VfhParams(), angles, scans)
    rows = [
        {'name': 'VFH+ step (add_scan + compute), median', 'value': statistics.median(t_step),
         'unit': 'ms', 'goal': f'< {GOAL_MS:g} ms',
         'met': statistics.median(t_step) < GOAL_MS, 'note': note},
        {'name': 'VFH+ step, 95th percentile (CPU time)', 'value': _p95(t_cpu), 'unit': 'ms',
         'goal': f'< {2 * GOAL_MS:g} ms', 'met': _p95(t_cpu) < 2 * GOAL_MS,
         'note': 'thread CPU time: without the waits a loaded machine adds'},
        {'name': 'VFH+ step, 95th percentile (wall)', 'value': _p95(t_step), 'unit': 'ms',
         'goal': '', 'met': None, 'note': 'includes preemption by other processes'},
        {'name': 'certainty grid update (add_scan), median',
         'value': statistics.median(t_scan), 'unit': 'ms', 'goal': '', 'met': None,
         'note': 'HIMM: hits + beam clearing'},
        {'name': 'histograms + direction + speed (compute), median',
         'value': statistics.median(t_compute), 'unit': 'ms', 'goal': '', 'met': None,
         'note': 'primary, binary, masked, valleys, cost'},
    ]
    wide = VfhParams(window_cells=61)
    t_wide = _time_steps(wide, angles, scans)[2]
    rows.append({'name': 'VFH+ step with a 61-cell window, median',
                 'value': statistics.median(t_wide), 'unit': 'ms', 'goal': '', 'met': None,
                 'note': "Player's window size, for comparison"})
    pose = scans[0][0]
    times = []
    for _ in range(100):
        t0 = time.perf_counter()
        world.raycast((pose.x, pose.y), pose.yaw, angles, 20.0)
        times.append((time.perf_counter() - t0) * 1e3)
    rows.append({'name': 'sim raycast, 360 beams x 40 discs, median',
                 'value': statistics.median(times), 'unit': 'ms', 'goal': '< 1 ms',
                 'met': statistics.median(times) < 1.0, 'note': 'sim/obstacles.py'})
    return rows


if __name__ == '__main__':
    for row in run():
        print(row)
