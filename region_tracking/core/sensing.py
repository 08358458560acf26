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
The target sensor as the strategies model it: one shared planner parameter.

A strategy that reasons about what a robot can see (which cells it watches, when a lost
target should have been seen again, how far a goal covers) declares its range with
:func:`sensing_range_field` and lists ``sensing_range`` in its ``unprefixed`` names: every such
strategy then reads the one planner parameter ``sensing_range``, and none depends on another.
"""

from __future__ import annotations

from typing import Any

from region_tracking.core.params import param

#: Default target sensor range (m): the paper's 8 m omnidirectional sensor.
DEFAULT_SENSING_RANGE = 8.0


def sensing_range_field() -> Any:
    """Return the dataclass field of the shared ``sensing_range`` parameter (m)."""
    return param(DEFAULT_SENSING_RANGE, 'Target sensor range of every robot, for the '
                 'strategies that model what a robot sees.', unit='m', low=0.0, high=1000.0,
                 low_open=True)
