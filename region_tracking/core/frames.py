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
Coordinate frames per REP 105, one set of names for every node (as robot_localization names them).

Each robot has map -> odom -> base_link (map -> base_link without wheel odometry), the
laser mounted on base_link. `map` is the team's shared frame (one datum); `odom`,
`base_link` and `laser` are per robot, so in a namespace they carry it as a prefix:
`robot1/odom`, `robot1/base_link`, `robot1/laser` in /robot1. A name that already holds a
'/' is taken as it is.
"""

from __future__ import annotations

from dataclasses import dataclass

from region_tracking.core.params import param


@dataclass
class FrameConfig:
    """The frame parameters every node declares (REP 105 names)."""

    map_frame: str = param('map', "The team's shared world frame (REP 105 map): goals, team "
                           'topics, odometry/filtered. Never prefixed.', read_only=True)
    odom_frame: str = param('odom', "The robot's continuous odometry frame (REP 105 odom); "
                            "prefixed with the namespace ('robot1/odom') unless it holds a "
                            "'/'.", read_only=True)
    base_frame: str = param('base_link', "The robot's body frame (REP 105 base_link); "
                            'prefixed like odom_frame.', read_only=True)

    def validate(self) -> None:
        """Raise ValueError for an empty frame name or robot frames equal to map."""
        for name in ('map_frame', 'odom_frame', 'base_frame'):
            value = getattr(self, name)
            if not isinstance(value, str) or not value.strip() or value.startswith('/'):
                raise ValueError(f'{name} must be a non-empty frame name without a leading '
                                 f"'/', got {value!r}")
        if self.map_frame in (self.odom_frame, self.base_frame) or \
                self.odom_frame == self.base_frame:
            raise ValueError('map_frame, odom_frame and base_frame must differ, got '
                             f'{self.map_frame!r}, {self.odom_frame!r}, {self.base_frame!r}')


def prefixed(frame: str, namespace: str) -> str:
    """Return frame with the namespace as prefix ('robot1/base_link'); as is if it holds '/'."""
    prefix = namespace.strip('/')
    if not prefix or '/' in frame:
        return frame
    return f'{prefix}/{frame}'


@dataclass(frozen=True)
class Frames:
    """The resolved frame names of one robot (world is the map frame)."""

    world: str
    odom: str
    base: str
    laser: str

    @classmethod
    def of(cls, config: FrameConfig, namespace: str) -> 'Frames':
        """Resolve config's names for the robot in namespace."""
        return cls(world=config.map_frame, odom=prefixed(config.odom_frame, namespace),
                   base=prefixed(config.base_frame, namespace),
                   laser=prefixed('laser', namespace))
