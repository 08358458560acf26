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
An experiment scenario: the world, the team, the sweep; read from and written to YAML.

A scenario file (config/experiments/<name>.yaml) looks like::

    name: fig3          # and description: output names
    world: {bounds: [0, 0, 50, 50], target_model: random, target_speed: 0.5, ...}
                        # any sim.world.WorldConfig field (waypoints / groups models too)
    obstacles: {circles: [], rectangles: [], polygons: []}
                        # [[x, y, r]], [[x0, y0, x1, y1]], [[[x, y], ...]]
    robots: 3           # placed at random free points, as the targets
    targets: 12
    sensor: {max_range: 8.0, noise_std: 0.0, miss_prob: 0.0, false_alarm_rate: 0.0}
                        # any sim.sensors.TargetSensor field (occlusion too); the range is
                        # also the Observation's
    planner: {grid_resolution: 1.0}      # any PlannerConfig field but strategy/comm_range;
                                         # bounds default to the world's
    strategies: [global_max, local_gradient, cog_following]
    comm_ranges: [inf, 48, 40, 32, 24, 16, 8]   # m; inf (or -1) = unlimited
    variants:           # optional: named strategy variants usable in strategies
      plus_goals: {strategy: region_plus, planner: {plus_memory: false, plus_prior: false}}
    runs: 10
    duration: 600.0     # simulated s per run
    dt: 0.1             # world step, s
    plan_rate: 1.0      # Hz, every robot plans this often
    seed: 1000          # run i uses seed + i, the same for every strategy and range
    workers: 2
    track_memory: 0.0   # s a robot keeps reporting a target it lost (0 = only what it sees)
    reuse_range_free: true  # strategies without communication (COG Following) and the
                            # centralised planners: run once per seed, reuse at every range
    reuse_identical_ranges: true  # ranges in waves, largest first; reuse a run in which no
                            # two robots were ever farther apart than a smaller range
    navigation: auto    # vfh with obstacles, direct (go-to-goal) without; or name one
    planner_map: false  # true: planners know the obstacles (map-aware utility)

Every key is optional (defaults: the paper's Section 4.1 study). Unknown keys are refused,
so a typo does not silently run the default. Besides the planner's STRATEGIES, ``strategies``
may name ``oracle`` (simulation only: region_tracking.sim.oracle, every target known) and any
label of ``variants`` (a planner strategy with planner fields of its own, for ablations).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
import math
import os
from typing import Optional
import warnings

from region_tracking.core.planner import PlannerConfig, STRATEGIES
from region_tracking.sim.central import CENTRAL
from region_tracking.sim.obstacles import ObstacleMap
from region_tracking.sim.oracle import OracleConfig
from region_tracking.sim.sensors import TargetSensor
from region_tracking.sim.world import WorldConfig
import yaml

#: The three methods the paper compares (Section 4.1), the default of a scenario.
PAPER_STRATEGIES = ('global_max', 'local_gradient', 'cog_following')
#: Strategies only the simulation can run (not planner strategies).
SIM_STRATEGIES = tuple(CENTRAL)

#: How batch robots drive: go-to-goal, or the VFH+ navigator core on simulated scans;
#: 'auto' (the default) is 'vfh' in a world with obstacles and 'direct' in an open one.
NAVIGATION = ('auto', 'direct', 'vfh')

#: The warning of a scenario that asks for go-to-goal driving among obstacles.
DIRECT_AMONG_OBSTACLES = (
    'navigation "direct" (go-to-goal) in a world with obstacles: robots stall against walls '
    'instead of driving round them as the VFH+ navigator does over DDS, so rankings of '
    'strategies among obstacles are not meaningful; leave navigation out (auto) or say vfh')

#: Where the scenario files live in the source tree (config/experiments/).
SOURCE_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), 'config', 'experiments')


def _default_world() -> dict:
    return {'bounds': [0.0, 0.0, 50.0, 50.0], 'target_model': 'random',
            'target_speed': 0.5, 'heading_change_rate': 0.1, 'robot_max_speed': 1.0,
            'robot_max_turn_rate': 1.5}


@dataclass
class Scenario:
    """One study: the world, the team, the strategies and ranges swept, runs and timing."""

    name: str = 'fig3'
    description: str = ''
    world: dict = field(default_factory=_default_world)
    obstacles: dict = field(default_factory=dict)
    robots: int = 3
    targets: int = 12
    sensor: dict = field(default_factory=lambda: {'max_range': 8.0})
    planner: dict = field(default_factory=lambda: {'grid_resolution': 1.0})
    strategies: list = field(default_factory=lambda: list(PAPER_STRATEGIES))
    comm_ranges: list = field(default_factory=lambda: [math.inf, 48.0, 40.0, 32.0, 24.0,
                                                       16.0, 8.0])
    runs: int = 10
    duration: float = 600.0
    dt: float = 0.1
    plan_rate: float = 1.0
    seed: int = 1000
    workers: int = 2
    #: s; > 0: each robot keeps reporting a target it lost for this long, at the last place it
    #: saw it (a coasting tracker; needs the perfect sensor). 0 = report what is in view now.
    track_memory: float = 0.0
    #: Run strategies that ignore the comm range (COG Following, oracle) once per seed, at
    #: the first range, and reuse that run for the others (their results are identical).
    reuse_range_free: bool = True
    #: Run the other strategies one job per seed over every range, largest first, and reuse
    #: a run in which no two robots were ever farther apart than a smaller range for it
    #: (exact: the planner kept every teammate; see sweep.run_sweep).
    reuse_identical_ranges: bool = True
    #: label -> {'strategy': a planner strategy, 'planner': {PlannerConfig fields}}.
    variants: dict = field(default_factory=dict)
    #: How robots drive to their goals: 'direct' (go-to-goal, fast; fine in open worlds),
    #: 'vfh' (the navigator's VFH+ core on simulated scans, as over DDS; ~10x slower) or
    #: 'auto': vfh when the world has obstacles, else direct (resolved on construction).
    navigation: str = 'auto'
    #: True: every planner knows the obstacles (RegionPlanner.set_map), as the node does with
    #: a map topic. False: the planner plans in open space (the paper).
    planner_map: bool = False

    def __post_init__(self) -> None:
        """Normalise the ranges (inf / -1 / 'inf' = unlimited) and validate everything."""
        self.comm_ranges = [parse_range(r) for r in self.comm_ranges]
        self.validate()
        obstacles = self.obstacle_map()
        cluttered = bool(len(obstacles.circles) or len(obstacles.segments))
        if self.navigation == 'auto':
            self.navigation = 'vfh' if cluttered else 'direct'
        elif self.navigation == 'direct' and cluttered:
            warnings.warn(f'{self.name}: {DIRECT_AMONG_OBSTACLES}', stacklevel=3)

    def validate(self) -> None:
        """Raise ValueError with a clear reason when the scenario cannot run."""
        if self.navigation not in NAVIGATION:
            raise ValueError(f'navigation must be one of {list(NAVIGATION)}, '
                             f'got {self.navigation!r}')
        if not isinstance(self.planner_map, bool):
            raise ValueError(f'planner_map must be true or false, got {self.planner_map!r}')
        if not isinstance(self.reuse_identical_ranges, bool):
            raise ValueError(f'reuse_identical_ranges must be true or false, '
                             f'got {self.reuse_identical_ranges!r}')
        if not isinstance(self.reuse_range_free, bool):
            raise ValueError(f'reuse_range_free must be true or false, '
                             f'got {self.reuse_range_free!r}')
        for name in ('robots', 'targets', 'runs', 'workers', 'seed'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError(f'{name} must be an integer >= 0, got {value!r}')
        if self.robots < 1 or self.runs < 1 or self.workers < 1:
            raise ValueError('robots, runs and workers must be >= 1')
        for name in ('duration', 'dt', 'plan_rate'):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f'{name} must be finite and > 0, got {value!r}')
        memory = float(self.track_memory)
        if not (math.isfinite(memory) and memory >= 0.0):
            raise ValueError(f'track_memory must be finite and >= 0, got {memory!r}')
        if memory > 0.0:
            perfect = self.sensor_model()
            if perfect.noise_std or perfect.miss_prob or perfect.false_alarm_rate:
                raise ValueError('track_memory needs the perfect sensor (no noise, misses or '
                                 'false alarms): it follows targets by their true identity')
        if self.plan_rate * self.dt > 1.0 + 1e-9:
            raise ValueError('plan_rate must be at most 1 / dt (one plan per world step)')
        for label, variant in self.variants.items():
            if (not isinstance(variant, dict) or set(variant) - {'strategy', 'planner'}
                    or variant.get('strategy') not in STRATEGIES
                    or not isinstance(variant.get('planner', {}), dict)):
                raise ValueError(f'variants: {label!r} must be {{strategy: one of '
                                 f'{list(STRATEGIES)}, planner: {{...}}}}, got {variant!r}')
        known = list(STRATEGIES) + list(SIM_STRATEGIES) + list(self.variants)
        if not self.strategies or any(s not in known for s in self.strategies):
            raise ValueError(f'strategies must be a non-empty subset of {known}, '
                             f'got {self.strategies!r}')
        if not self.comm_ranges:
            raise ValueError('comm_ranges must not be empty')
        bad = {'strategy', 'comm_range'} & set(self.planner)
        if bad:
            raise ValueError(f'planner: {sorted(bad)} are set by the sweep, not the scenario')
        self.world_config()
        self.obstacle_map()
        self.sensor_model()
        for strategy in self.strategies:
            for comm in self.comm_ranges:
                self.planner_config(strategy, comm)

    # -- the pieces -----------------------------------------------------------------------

    def world_config(self) -> WorldConfig:
        """Return the world's configuration (WorldConfig fields from the 'world' section)."""
        known = {f.name for f in fields(WorldConfig)}
        unknown = set(self.world) - known
        if unknown:
            raise ValueError(f'world: unknown key(s) {sorted(unknown)}; known: {sorted(known)}')
        values = dict(self.world)
        if 'bounds' in values:
            values['bounds'] = tuple(float(v) for v in values['bounds'])
        return WorldConfig(**values)

    def obstacle_map(self) -> ObstacleMap:
        """Return the static obstacles (ObstacleMap.from_dict of the 'obstacles' section)."""
        unknown = set(self.obstacles) - {'circles', 'rectangles', 'polygons'}
        if unknown:
            raise ValueError(f'obstacles: unknown key(s) {sorted(unknown)}')
        return ObstacleMap.from_dict(self.obstacles)

    def sensor_model(self) -> TargetSensor:
        """Return the target sensor (TargetSensor fields from the 'sensor' section)."""
        known = {f.name for f in fields(TargetSensor)}
        unknown = set(self.sensor) - known
        if unknown:
            raise ValueError(f'sensor: unknown key(s) {sorted(unknown)}; known: {sorted(known)}')
        return TargetSensor(**self.sensor)

    def planner_config(self, strategy: str, comm_range: float) -> PlannerConfig:
        """Return the validated PlannerConfig of one strategy at one range (inf = -1)."""
        values = dict(self.planner)
        if strategy in self.variants:
            values.update(self.variants[strategy].get('planner', {}))
            strategy = self.variants[strategy]['strategy']
        elif strategy in SIM_STRATEGIES:
            strategy = STRATEGIES[0]    # unused: the runner plans these itself
        values.setdefault('bounds', tuple(float(v) for v in self.world_config().bounds))
        values['bounds'] = tuple(float(v) for v in values['bounds'])
        return PlannerConfig().with_changes(strategy=strategy,
                                            comm_range=planner_range(comm_range), **values)

    def oracle_config(self) -> OracleConfig:
        """Return the oracle's settings: the scenario's sensing range, defaults otherwise."""
        return OracleConfig(sensing_range=float(self.sensor_model().max_range))

    def seeds(self) -> list[int]:
        """Return the seed of every run (run i: seed + i)."""
        return [self.seed + i for i in range(self.runs)]

    def to_dict(self) -> dict:
        """Return plain data that :func:`load` reads back (inf written as 'inf')."""
        data = asdict(self)
        data['comm_ranges'] = [range_label(r) for r in self.comm_ranges]
        return data


def parse_range(value) -> float:
    """Return a comm range in metres: inf for 'inf', inf, -1 or None; else a number > 0."""
    if value is None or (isinstance(value, str) and value.strip().lower() in
                         ('inf', 'infinity', 'unlimited', '-1')):
        return math.inf
    number = float(value)
    if number == -1.0 or number == math.inf:
        return math.inf
    if not (math.isfinite(number) and number > 0.0):
        raise ValueError(f'a comm range must be > 0 m or inf, got {value!r}')
    return number


def planner_range(comm_range: float) -> float:
    """Return the planner's comm_range for a range in metres (inf -> -1, unlimited)."""
    return -1.0 if math.isinf(comm_range) else float(comm_range)


def range_label(comm_range: float):
    """Return 'inf' or the range as a number, for tables, CSV and YAML."""
    if math.isinf(comm_range):
        return 'inf'
    return int(comm_range) if float(comm_range).is_integer() else float(comm_range)


def resolve(name_or_path: str) -> str:
    """
    Return the path of a scenario: an existing file, or <name>.yaml among the packaged ones.

    Looks in config/experiments of the source tree, then in the installed share directory
    (ament index) of region_tracking.
    """
    if os.path.isfile(name_or_path):
        return name_or_path
    candidates = [os.path.join(SOURCE_DIR, name_or_path + '.yaml')]
    if os.path.isfile(candidates[0]):
        return candidates[0]
    try:
        from ament_index_python.packages import get_package_share_directory
        share = get_package_share_directory('region_tracking')
        candidates.append(os.path.join(share, 'config', 'experiments', name_or_path + '.yaml'))
    except (ImportError, LookupError, ValueError, OSError):
        pass
    if os.path.isfile(candidates[-1]):
        return candidates[-1]
    raise FileNotFoundError(f'no scenario {name_or_path!r} (looked in {candidates})')


def load(name_or_path: str, overrides: Optional[dict] = None) -> Scenario:
    """Read a scenario YAML (a path or a packaged name), apply overrides, validate it."""
    with open(resolve(name_or_path), encoding='utf-8') as handle:
        data = yaml.safe_load(handle) or {}
    if not isinstance(data, dict):
        raise ValueError(f'{name_or_path}: a scenario is a YAML mapping')
    data.update({k: v for k, v in (overrides or {}).items() if v is not None})
    known = {f.name for f in fields(Scenario)}
    unknown = set(data) - known
    if unknown:
        raise ValueError(f'{name_or_path}: unknown key(s) {sorted(unknown)}; '
                         f'known: {sorted(known)}')
    return Scenario(**data)


def dump(scenario: Scenario, path: str) -> None:
    """Write a scenario to a YAML file."""
    with open(path, 'w', encoding='utf-8') as handle:
        yaml.safe_dump(scenario.to_dict(), handle, sort_keys=False)
