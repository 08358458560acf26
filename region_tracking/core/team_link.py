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
What a robot's reports may cost on its radio, and what gives way when the link is full.

Radio mode (docs/deployment.md) sends each robot's report (core/team_report.py) to its team
over a link of ``link_rate`` bit/s, of which reports may take ``link_share`` (the rest is
left to discovery, whose bursts come when robots join or return, and to anything else on
the radio). One report costs :func:`report_cost`: its frame, once per copy (one copy by
multicast, one per teammate by unicast). :func:`plan` then says how often and how big:

1. Reports go at ``max_report_rate`` while they fit.
2. A full link lowers the rate, down to ``min_report_rate`` (teammates forget a robot
   silent for their ``peer_timeout``: the floor keeps several reports inside it).
3. Below the floor the targets give way: a report keeps as many as fit at the floor rate,
   nearest to the robot first (:func:`targets_by_priority`): the ones it sees best, and the
   ones its teammates, elsewhere, are least likely to see themselves. The pose always goes:
   a robot whose pose its teammates lose drops out of their robot density altogether.
4. If even the pose alone does not fit at the floor, the rate goes below it (:attr:`LinkPlan.
   degraded`), and the node says so.
5. While the team's discovery runs (a robot joined or came back: its DDS participant and
   endpoints are announced to every teammate at once, and repaired when the link dropped
   some), reports go at the floor rate (``hold``): discovery goes first, since a teammate
   not discovered gets no report at all.

A report that is not due yet is not queued: the newest one replaces it (the state is
replaced every report; an old one is worth nothing once a newer exists). No rclpy here.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from region_tracking.core.params import param, validate as validate_params
from region_tracking.core.team_report import frame_bytes, payload_bytes


@dataclass
class TeamLinkConfig:
    """The team_link node's parameters (radio mode)."""

    named_topics: bool = param(True, 'Also offer /<robot>/team/pose and /<robot>/team/targets '
                               'on the team domain (published only while something there '
                               'subscribes, such as a base station): 2 endpoints more in '
                               "every teammate's discovery.", read_only=True)
    reliable: bool = param(False, 'Send /team/reports reliable (keep last 1) instead of best '
                           'effort: acknowledgements and repairs cost radio bytes, and a '
                           'report is replaced by the next anyway.', read_only=True)
    max_report_rate: float = param(2.0, 'Most reports a second this robot sends its team.',
                                   unit='Hz', low=0.1, high=50.0)
    min_report_rate: float = param(1.0, 'A full link lowers the report rate down to this, '
                                   'then drops targets (farthest first) instead; keep several '
                                   "reports inside the planners' peer_timeout.", unit='Hz',
                                   low=0.05, high=50.0)
    link_rate: float = param(0.0, "This robot's radio data rate; 0: not limited (reports go "
                             'at max_report_rate with every target).', unit='bit/s', low=0.0,
                             high=1e10)
    link_share: float = param(0.5, 'Share of link_rate reports may take (the rest is left to '
                              'discovery bursts and other traffic).', low=0.0, high=1.0,
                              low_open=True)
    report_copies: int = param(-1, 'Copies of each report the radio carries: 1 by multicast, '
                               'one per teammate by unicast; -1: 1, or the teammates heard '
                               'when the team has static peers (multicast dropped).', low=1,
                               high=10000, special=(-1,))
    max_teammates: int = param(64, "At most this many teammates' reports are passed on to "
                               "the robot's own graph (more are dropped, with a warning).",
                               low=1, high=10000, read_only=True)

    def validate(self) -> None:
        """Raise ValueError for a value out of range or min_report_rate > max_report_rate."""
        validate_params(self)
        if self.min_report_rate > self.max_report_rate:
            raise ValueError(f'min_report_rate ({self.min_report_rate}) must not exceed '
                             f'max_report_rate ({self.max_report_rate})')


@dataclass(frozen=True)
class LinkPlan:
    """How often and with how many targets a robot reports now."""

    interval: float         # s between reports
    max_targets: int        # targets per report
    degraded: bool          # even the pose alone does not fit at min_report_rate

    @property
    def rate(self) -> float:
        """Return the report rate, Hz."""
        return 1.0 / self.interval


def report_cost(name: str, targets: int, copies: int, unicast: bool) -> int:
    """Return the radio bytes of one report of a robot (with its pose) to its whole team."""
    return max(1, copies) * frame_bytes(payload_bytes(name, True, targets), unicast)


def budget_bytes(link_rate: float, link_share: float) -> float:
    """Return the bytes a second reports may take (inf when the link is not limited)."""
    return math.inf if link_rate <= 0.0 else link_rate / 8.0 * link_share


def plan(name: str, targets: int, copies: int, unicast: bool, budget: float,
         max_rate: float, min_rate: float, hold: bool = False) -> LinkPlan:
    """
    Return the plan for a report of name with targets targets (see the module docstring).

    hold: discovery runs (rule 5); it changes nothing on a link that is not limited.
    """
    if not budget < math.inf:
        return LinkPlan(1.0 / max_rate, targets, False)
    if hold:
        max_rate = min(max_rate, min_rate)
    keep = targets
    while keep > 0 and report_cost(name, keep, copies, unicast) * min_rate > budget:
        # drop all the targets that cannot fit at once, then step to the exact count
        over = report_cost(name, keep, copies, unicast) - budget / min_rate
        keep = max(0, min(keep - 1, keep - int(over // (8 * max(1, copies)))))
    cost = report_cost(name, keep, copies, unicast)
    interval = max(1.0 / max_rate, cost / budget)
    return LinkPlan(interval, keep, interval > 1.0 / min_rate + 1e-9)


def copies_for(report_copies: int, unicast: bool, teammates: int) -> int:
    """Return the copies each report costs: report_copies, or its automatic value."""
    if report_copies > 0:
        return report_copies
    return max(1, teammates) if unicast else 1


def targets_by_priority(targets: np.ndarray, own_xy) -> np.ndarray:
    """Return targets (k, 2+) ordered nearest to own_xy first (ties keep their order)."""
    points = np.asarray(targets, dtype=float)
    if own_xy is None or len(points) < 2:
        return points
    distance = np.hypot(points[:, 0] - own_xy[0], points[:, 1] - own_xy[1])
    return points[np.argsort(distance, kind='stable')]


class Pacer:
    """When the next report may go: at least plan.interval after the last one (steady s)."""

    def __init__(self) -> None:
        self.last = -math.inf

    def wait(self, now: float, interval: float) -> float:
        """Return the seconds until a report may go (0: now)."""
        return max(0.0, self.last + interval - now)

    def sent(self, now: float) -> None:
        """Note that a report went at now."""
        self.last = now
