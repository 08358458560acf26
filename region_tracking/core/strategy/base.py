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
The Strategy interface: what a motion strategy is to the planner, the node and the sweeps.

A strategy is a class with

- ``name`` (the value of the planner's ``strategy`` parameter), ``summary`` (one line for
  the docs and the parameter description), ``label`` (its name in tables and plots),
  ``communicates`` (False: it uses no teammate's message, so its runs do not depend on the
  radio range and a sweep runs it once per seed) and ``marker`` (its matplotlib marker);
- ``Config``: a dataclass whose fields are declared with
  :func:`region_tracking.core.params.param` (default, description, unit, range). Each field
  becomes a flat parameter of :class:`~region_tracking.core.planner.PlannerConfig` (and of the
  planner node) named ``prefix + field`` (fields listed in ``unprefixed`` keep their own name,
  so two strategies may share one declared in a shared module, e.g. ``sensing_range`` of
  core/sensing.py). An optional ``validate()`` method
  on the Config checks what a range cannot (e.g. do1 < do2);
- ``plan(ctx) -> Plan``: one goal for the robot ``ctx.view.self_name``. The planner builds one
  strategy object per planner (``settings`` is its Config), so a strategy may keep memory
  between plans on ``self`` (per robot name: a planner may serve several robots).

The registry (``region_tracking.core.strategy``) lists the modules, one line each; a module
defines ``STRATEGY = TheClass``. :class:`Plan` lives here (re-exported by core/planner.py) so
a strategy module never imports the planner.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, MISSING, replace
from typing import Any, ClassVar, Optional, TYPE_CHECKING

import numpy as np

from region_tracking.core import params
from region_tracking.core.geometry import Pose2D
from region_tracking.core.team import TeamState, TeamView

if TYPE_CHECKING:   # the planner imports this module; the type is for the checker only
    from region_tracking.core.planner import RegionPlanner


@dataclass
class Plan:
    """One planning result: the goal and why, plus the fields it came from."""

    goal: Pose2D                          # always finite, inside bounds
    strategy: str
    reason: str                           # why this goal
    urgency: Optional[np.ndarray] = None  # (ny, nx), None for cog_following
    utility: Optional[np.ndarray] = None  # (ny, nx), None for cog_following
    exploring: bool = False               # True when there was nothing to track
    robots: int = 0                       # robots taken into account (self included)
    targets: int = 0                      # targets taken into account (after merging)
    robot_density: Optional[np.ndarray] = field(default=None, repr=False)
    target_density: Optional[np.ndarray] = field(default=None, repr=False)


@dataclass
class Context:
    """What a strategy plans from: the planner (grid, region, fields), the team, the robot."""

    planner: RegionPlanner    # the RegionPlanner (grid, region, config, densities, explore)
    team: TeamState           # scoped to the planner's comm_range, peer_timeout, bounds
    view: TeamView            # what self sees now (teammates in range, merged targets)
    me: Pose2D                # self's pose
    now: float                # s


@dataclass(frozen=True)
class NoConfig:
    """A strategy without parameters of its own."""


class Strategy:
    """Base class of a motion strategy (see the module docstring)."""

    name: ClassVar[str] = ''
    summary: ClassVar[str] = ''
    label: ClassVar[str] = ''
    communicates: ClassVar[bool] = True
    marker: ClassVar[str] = 'o'
    Config: ClassVar[type] = NoConfig
    prefix: ClassVar[str] = ''
    unprefixed: ClassVar[tuple] = ()

    def __init__(self, settings: Any) -> None:
        """Keep the strategy's settings (an instance of its Config)."""
        self.settings = settings

    def plan(self, ctx: Context) -> Plan:
        """Return the goal of ctx.view.self_name."""
        raise NotImplementedError

    # The flat parameters ----------------------------------------------------------------
    @classmethod
    def flat_name(cls, field_name: str) -> str:
        """Return the planner parameter that holds this strategy's field field_name."""
        return field_name if field_name in cls.unprefixed else cls.prefix + field_name

    @classmethod
    def flat_fields(cls) -> list[tuple[str, Any, Any]]:
        """Return (flat name, field, spec) of every Config field declared with param()."""
        result = []
        specs = {s.name: s for s in params.specs(cls.Config)}
        for f in fields(cls.Config):
            if f.name in specs:
                result.append((cls.flat_name(f.name), f, specs[f.name]))
        return result

    @classmethod
    def settings_from(cls, config: Any) -> Any:
        """Return the Config built (by keyword) from a PlannerConfig's flat fields."""
        return cls.Config(**{f.name: getattr(config, flat) for flat, f, _ in cls.flat_fields()})

    @classmethod
    def validate_settings(cls, config: Any) -> None:
        """Raise ValueError (naming the flat parameter) when config's values are unusable."""
        settings = cls.settings_from(config)
        for flat, f, spec in cls.flat_fields():
            reason = params.check(spec, getattr(settings, f.name))
            if reason:
                raise ValueError(f'{flat} {reason}')
        check = getattr(settings, 'validate', None)
        if callable(check):
            check()


def add_strategy_fields(cls: type, strategies: Any) -> type:
    """
    Add every strategy's flat parameters to the (not yet dataclass) class cls; return it.

    Used as a class decorator under ``@dataclass``: the fields are appended after cls's own.
    A flat name declared by two strategies must be declared identically (one parameter).
    """
    annotations = cls.__dict__.get('__annotations__', {})
    seen: dict[str, Any] = {}
    for strategy in strategies:
        for flat, f, spec in strategy.flat_fields():
            if flat in annotations and flat not in seen:
                raise ValueError(f'strategy {strategy.name}: parameter {flat} clashes with a '
                                 f'planner parameter')
            if flat in seen:
                if seen[flat] != replace(spec, name=seen[flat].name):
                    raise ValueError(f'strategy {strategy.name}: parameter {flat} is declared '
                                     f'differently by another strategy')
                continue
            seen[flat] = spec
            annotations[flat] = f.type if isinstance(f.type, str) else f.type.__name__
            if f.default is not MISSING:
                value = field(default=f.default, metadata=f.metadata)
            else:
                value = field(default_factory=f.default_factory, metadata=f.metadata)
            setattr(cls, flat, value)
    cls.__annotations__ = annotations
    return cls
