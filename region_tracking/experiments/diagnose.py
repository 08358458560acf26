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
Why a strategy scores what it scores: what each robot knew and did, per plan period.

    python -m region_tracking.experiments.diagnose streets --comm-ranges 8 --seed 7100 \
        --runs 3 --duration 300 --strategies horizon_cover global_max acmommt \
        --out docs/results/diagnose/streets_8m.md

For every run, once per plan period (the runner's probe, so the very runs of a table), with
the true state beside what each robot planned from:

- ``heard``: teammates in the robot's plan (Plan.robots - 1: those in radio range);
- ``known``: targets the robot planned with (Plan.targets: merged reports, plus remembered
  tracks for a strategy with memory), as a share of the true targets;
- ``own``: share of the true targets the robot itself sees; ``idle``: share of robots that
  see no target; ``overlap``: share of the targets seen by two robots or more;
- ``to_target``: mean distance from a robot to its nearest true target (m);
  ``missed_at``: mean distance from an unobserved target to its nearest robot (m);
- ``exploring``: share of plans with nothing to track; ``switches``: goal jumps of more
  than half the sensing range between two plans of a robot, per robot and minute;
  ``still``: share of (robot, period) moving less than 0.1 m/s;
- ``hidden``: with an occluding sensor among obstacles, share of the targets within range
  of some robot but hidden from every robot in range by a wall.

The table has one row per strategy and range (means over the runs); it is meant to sit
beside a results table and say where the Observation is lost: targets nobody knows of
(known), known targets nobody is near (missed_at, idle), robots on the same targets
(overlap), goals that change too often (switches) or robots that look instead of track
(exploring).
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Optional

import numpy as np

from region_tracking.experiments import scenario as scen
from region_tracking.experiments.runner import run_once
from region_tracking.sim.sensors import observed_in_sight

#: The diagnostics of a run, in table order.
COLUMNS = ('observation', 'heard', 'known', 'own', 'idle', 'overlap', 'to_target',
           'missed_at', 'exploring', 'switches', 'still', 'hidden')


class DiagnosticProbe:
    """The runner's probe: per plan period, what each robot knew against the true state."""

    def __init__(self, scenario: scen.Scenario) -> None:
        """Keep the sensing range, the plan period and the occluding obstacles (if any)."""
        self.range = float(scenario.sensor_model().max_range)
        self.period = 1.0 / float(scenario.plan_rate)
        obstacles = scenario.obstacle_map()
        cluttered = bool(len(obstacles.circles) or len(obstacles.segments))
        self.obstacles = obstacles if (scenario.sensor_model().occlusion and cluttered) else None
        self.samples: dict[str, list[float]] = {c: [] for c in COLUMNS if c != 'observation'}
        self._last_goals: Optional[np.ndarray] = None
        self._last_xy: Optional[np.ndarray] = None
        self._switches = 0
        self._plans = 0

    def _sees(self, robots: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """Return (M, N): robot m sees target n (range, and line of sight when occluded)."""
        d = np.hypot(targets[None, :, 0] - robots[:, None, 0],
                     targets[None, :, 1] - robots[:, None, 1])
        near = d <= self.range
        if self.obstacles is None:
            return near
        out = np.zeros_like(near)
        for m in range(len(robots)):
            out[m] = observed_in_sight(robots[m:m + 1], targets, self.range, self.obstacles)
        return out

    def __call__(self, now: float, poses: np.ndarray, targets: np.ndarray, planner,
                 plans: Optional[list] = None) -> None:
        """Record one plan period (the runner's probe)."""
        robots = np.asarray(poses, dtype=float)[:, :2]
        xy = np.asarray(targets, dtype=float).reshape(-1, 2)
        n = len(xy)
        put = self.samples
        if n:
            sees = self._sees(robots, xy)
            seen_by = sees.sum(axis=0)
            d = np.hypot(xy[None, :, 0] - robots[:, None, 0], xy[None, :, 1] - robots[:, None, 1])
            put['own'].append(float(sees.mean()))
            put['idle'].append(float((~sees.any(axis=1)).mean()))
            put['overlap'].append(float((seen_by >= 2).mean()))
            put['to_target'].append(float(d.min(axis=1).mean()))
            missed = seen_by == 0
            if missed.any():
                put['missed_at'].append(float(d[:, missed].min(axis=0).mean()))
            if self.obstacles is not None:
                in_range = (d <= self.range).any(axis=0)
                put['hidden'].append(float((in_range & missed).mean()))
        if self._last_xy is not None and len(self._last_xy) == len(robots):
            speed = np.hypot(*(robots - self._last_xy).T) / self.period
            put['still'].append(float((speed < 0.1).mean()))
        self._last_xy = robots.copy()
        live = [p for p in (plans or []) if p is not None]
        if not live or len(live) != len(robots):
            return
        put['heard'].append(float(np.mean([p.robots - 1 for p in live])))
        if n:
            put['known'].append(float(np.mean([p.targets for p in live])) / n)
        put['exploring'].append(float(np.mean([p.exploring for p in live])))
        goals = np.array([(p.goal.x, p.goal.y) for p in live])
        if self._last_goals is not None:
            jump = np.hypot(*(goals - self._last_goals).T)
            self._switches += int((jump > 0.5 * self.range).sum())
        self._last_goals = goals
        self._plans += len(live)

    def summary(self) -> dict:
        """Return the run's means (NaN where nothing was recorded)."""
        out = {k: (float(np.mean(v)) if v else math.nan) for k, v in self.samples.items()}
        minutes = self._plans * self.period / 60.0
        out['switches'] = self._switches / minutes if minutes else math.nan
        return out


def diagnose(scenario: scen.Scenario, strategy: str, comm_range: float, seed: int) -> dict:
    """Return the Observation and the diagnostics (COLUMNS) of one run."""
    probe = DiagnosticProbe(scenario)
    result = run_once(scenario, strategy, comm_range, seed, probe=probe)
    return {'observation': result.observation, **probe.summary()}


def table(rows: list[dict]) -> str:
    """Return the Markdown table of rows (strategy, comm_range, then the COLUMNS means)."""
    head = ['strategy', 'radio'] + list(COLUMNS)
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    keys = []
    for r in rows:
        if (r['strategy'], r['comm_range']) not in keys:
            keys.append((r['strategy'], r['comm_range']))
    for strategy, comm in keys:
        runs = [r for r in rows if r['strategy'] == strategy and r['comm_range'] == comm]
        cells = [strategy, str(comm)]
        for c in COLUMNS:
            values = [r[c] for r in runs if math.isfinite(r[c])]
            if not values:
                cells.append('')
            elif c in ('observation', 'to_target', 'missed_at', 'switches', 'heard'):
                cells.append(f'{np.mean(values):.1f}')
            else:
                cells.append(f'{100.0 * np.mean(values):.0f} %')
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'


def main(argv: Optional[list] = None) -> int:
    """Run the diagnostics of a scenario's strategies and print (or write) the table."""
    parser = argparse.ArgumentParser(prog='diagnose', description=__doc__.splitlines()[1])
    parser.add_argument('scenario')
    parser.add_argument('--strategies', nargs='+', required=True)
    parser.add_argument('--comm-ranges', nargs='+', default=['inf', '8'])
    parser.add_argument('--seed', type=int, required=True)
    parser.add_argument('--runs', type=int, default=3)
    parser.add_argument('--duration', type=float, default=None)
    parser.add_argument('--out', default=None)
    args = parser.parse_args(argv)
    overrides = {'duration': args.duration} if args.duration else {}
    scenario = scen.load(args.scenario, overrides)
    rows = []
    for comm in [scen.parse_range(r) for r in args.comm_ranges]:
        for strategy in args.strategies:
            for seed in range(args.seed, args.seed + args.runs):
                row = diagnose(scenario, strategy, comm, seed)
                rows.append({'strategy': strategy, 'comm_range': scen.range_label(comm),
                             'seed': seed, **row})
                print(f'{strategy} {scen.range_label(comm)} {seed}: '
                      f'{row["observation"]:.1f}', file=sys.stderr, flush=True)
    text = (f'{scenario.name}, seeds {args.seed}..{args.seed + args.runs - 1}, '
            f'{scenario.duration:g} s (experiments/diagnose.py)\n\n' + table(rows))
    print(text, end='')
    if args.out:
        with open(args.out, 'w', encoding='utf-8') as handle:
            handle.write(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
