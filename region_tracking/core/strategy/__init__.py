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
The strategy registry: every motion strategy of the planner, one line each.

Adding a strategy is one new module here (a :class:`~.base.Strategy` subclass with its
``Config``, its helpers and ``STRATEGY = TheClass``) plus its line in ``ENTRIES``. The
planner dispatches through :data:`REGISTRY`, PlannerConfig grows the strategy's parameters
(flat names, see base.py), and the planner node, the experiments (labels, whether a run
depends on the radio range) and the docs take the list from here. A strategy module imports
only shared modules (base.py, paper_fields.py, core/sensing.py, core/coverage.py, ...), never
another strategy, so removing one module and its line leaves the others working. The first
entry is the planner's default strategy.
Simulation-only centralised planners (the oracle, the upper bound) are not here: they live
in region_tracking/sim/central.py and no node can run them.
"""

from __future__ import annotations

import importlib

from region_tracking.core.strategy.base import (add_strategy_fields, Context, NoConfig, Plan,
                                                Strategy)

#: Module names under region_tracking.core.strategy, in the order the docs list them.
ENTRIES = (
    'global_max',
    'local_gradient',
    'acmommt',
    'region_plus',
    'cog_following',
    'horizon_cover',
    'voronoi',
    'greedy_primitives',
    'kolling_carpin',
)

REGISTRY: dict[str, type[Strategy]] = {}
for _entry in ENTRIES:
    _cls = importlib.import_module(f'{__name__}.{_entry}').STRATEGY
    REGISTRY[_cls.name] = _cls

#: The strategy names, in registry order.
NAMES = tuple(REGISTRY)
#: The planner's default strategy: the first entry.
DEFAULT = NAMES[0]


def get(name: str) -> type[Strategy]:
    """Return the Strategy class of name; ValueError (listing the names) when unknown."""
    try:
        return REGISTRY[name]
    except KeyError:
        raise ValueError(f'strategy must be one of {list(NAMES)}, got {name!r}') from None


def describe() -> str:
    """Return 'name (summary), ...' of every strategy, for parameter descriptions."""
    return ', '.join(f'{name} ({cls.summary})' for name, cls in REGISTRY.items())


__all__ = ['add_strategy_fields', 'Context', 'DEFAULT', 'describe', 'ENTRIES', 'get', 'NAMES',
           'NoConfig', 'Plan', 'REGISTRY', 'Strategy', 'with_parameters']


def with_parameters(cls: type) -> type:
    """Class decorator (under @dataclass): add every registered strategy's flat parameters."""
    return add_strategy_fields(cls, REGISTRY.values())
