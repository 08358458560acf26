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
A radio between robots: message loss, delay with jitter, and partitions that heal. No rclpy.

The paper's communication model is a disc (``comm_range``): inside it every message arrives
at once. :class:`Radio` adds what a real radio does to team traffic. Each message from one
robot to another is

* lost with probability ``loss`` (independently per message and receiver);
* lost when, at the time it is sent, a partition separates sender and receiver: during
  ``[start, end)`` of a :class:`Partition` the robots are split into groups and only robots
  of the same group hear each other; at ``end`` the partition heals;
* otherwise delivered ``delay + |N(0, jitter)|`` seconds after it was sent, in order per
  link (as a reliable DDS writer delivers; a later message never overtakes an earlier one).

:meth:`Radio.send` queues a message; :meth:`Radio.receive` returns the messages of one
receiver that have arrived by a time. The batch experiments (experiments/runner.py
``run_once(radio=...)``) pass every team report through it; over DDS the planner node
applies the same model to the team/pose and team/targets it receives when its ``radio``
parameter is set (a simulation-only filter on the receiving side; see docs/reliability.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import heapq
import math
import re
from typing import Any, Optional, Sequence

import numpy as np
from region_tracking.core.params import param


@dataclass(frozen=True)
class Partition:
    """From start to end (s) only robots of the same group hear each other."""

    start: float
    end: float
    groups: tuple           # tuple of tuples of robot names

    def __post_init__(self) -> None:
        """Check the time span and the groups."""
        if not (math.isfinite(self.start) and math.isfinite(self.end)
                and self.end > self.start):
            raise ValueError(f'partition needs finite start < end, got {self.start}, '
                             f'{self.end}')
        groups = tuple(tuple(str(n) for n in group) for group in self.groups)
        names = [n for group in groups for n in group]
        if len(names) != len(set(names)):
            raise ValueError(f'a robot is in two groups of a partition: {groups}')
        object.__setattr__(self, 'groups', groups)

    def separates(self, a: str, b: str, t: float) -> bool:
        """Return True if a and b cannot hear each other at time t."""
        if not self.start <= t < self.end:
            return False
        ga = next((i for i, g in enumerate(self.groups) if a in g), None)
        gb = next((i for i, g in enumerate(self.groups) if b in g), None)
        # a robot in no group is in a group of its own
        return ga is None or gb is None or ga != gb if a != b else False


@dataclass(frozen=True)
class RadioConfig:
    """Loss probability, delay and jitter (s), partitions; the default is a perfect radio."""

    loss: float = 0.0
    delay: float = 0.0
    jitter: float = 0.0
    partitions: tuple = ()

    def __post_init__(self) -> None:
        """Refuse values that make no sense."""
        if not (0.0 <= self.loss <= 1.0):
            raise ValueError(f'loss must be in [0, 1], got {self.loss!r}')
        for name in ('delay', 'jitter'):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 <= value <= 3600.0):
                raise ValueError(f'{name} must be in [0, 3600] s, got {value!r}')
        object.__setattr__(self, 'partitions', tuple(self.partitions))

    @property
    def perfect(self) -> bool:
        """Return True when the radio changes nothing."""
        return self.loss == 0.0 and self.delay == 0.0 and self.jitter == 0.0 \
            and not self.partitions


def parse_radio(text: str) -> RadioConfig:
    """
    Parse 'loss=0.3 delay=0.5 jitter=0.1 partition=60:120:robot1,robot2|robot3' ('' = perfect).

    Items are separated by spaces or semicolons; a partition gives start:end:groups with
    groups separated by '|' and names by ','. Several partition items may be given.
    """
    values: dict[str, Any] = {}
    partitions = []
    for item in [s for s in re.split(r'[;\s]+', text.strip()) if s]:
        key, sep, value = item.partition('=')
        if not sep:
            raise ValueError(f'radio: expected name=value, got {item!r}')
        if key in ('loss', 'delay', 'jitter'):
            values[key] = float(value)
        elif key == 'partition':
            start, end, groups = value.split(':', 2)
            partitions.append(Partition(float(start), float(end), tuple(
                tuple(n for n in g.split(',') if n) for g in groups.split('|'))))
        else:
            raise ValueError(f'radio: unknown item {key!r} (loss, delay, jitter, partition)')
    return RadioConfig(partitions=tuple(partitions), **values)


@dataclass(frozen=True)
class RadioParams:
    """The planner node's simulation-only radio parameter (declared once, here)."""

    radio: str = param('', 'Simulation only: a radio model for the team/pose and '
                       'team/targets this planner receives, e.g. "loss=0.3 delay=0.5 '
                       'jitter=0.1 partition=60:120:robot1|robot2,robot3" (loss probability, '
                       'delay and jitter in s, partitions from..to s after the planner '
                       'started, groups of robot names); empty = none (a real radio).',
                       read_only=True)


@dataclass(order=True)
class _InFlight:
    arrival: float
    order: int
    receiver: str = field(compare=False)
    sender: str = field(compare=False)
    payload: Any = field(compare=False)


class Radio:
    """Messages between named robots through a :class:`RadioConfig` (seeded, reproducible)."""

    def __init__(self, config: RadioConfig = RadioConfig(), seed: int = 0) -> None:
        """Use config; seed the loss and jitter draws."""
        self.config = config
        self.rng = np.random.default_rng(seed)
        self._queue: dict[str, list[_InFlight]] = {}
        self._last_arrival: dict[tuple[str, str], float] = {}
        self._order = 0
        #: Messages sent, lost at random, lost to a partition, delivered.
        self.sent = self.lost = self.partitioned = self.delivered = 0

    def separated(self, sender: str, receiver: str, t: float) -> bool:
        """Return True if a partition keeps sender from receiver at time t."""
        return any(p.separates(sender, receiver, t) for p in self.config.partitions)

    def send(self, sender: str, receiver: str, t: float, payload: Any) -> Optional[float]:
        """Send payload at time t; return its arrival time, or None if it is lost."""
        self.sent += 1
        cfg = self.config
        if self.separated(sender, receiver, t):
            self.partitioned += 1
            return None
        if cfg.loss > 0.0 and self.rng.random() < cfg.loss:
            self.lost += 1
            return None
        arrival = t + cfg.delay + (abs(float(self.rng.normal(0.0, cfg.jitter)))
                                   if cfg.jitter > 0.0 else 0.0)
        link = (sender, receiver)
        arrival = max(arrival, self._last_arrival.get(link, -math.inf))   # FIFO per link
        self._last_arrival[link] = arrival
        self._order += 1
        heapq.heappush(self._queue.setdefault(receiver, []),
                       _InFlight(arrival, self._order, receiver, sender, payload))
        return arrival

    def receive(self, receiver: str, t: float) -> list[tuple[float, str, Any]]:
        """Return [(arrival, sender, payload)] that reached receiver by time t, in order."""
        queue = self._queue.get(receiver)
        out = []
        while queue and queue[0].arrival <= t:
            item = heapq.heappop(queue)
            out.append((item.arrival, item.sender, item.payload))
        self.delivered += len(out)
        return out

    def in_flight(self) -> int:
        """Return how many messages are queued (sent, not yet received)."""
        return sum(len(q) for q in self._queue.values())

    def forget(self, names: Sequence[str]) -> None:
        """Drop the queues and link state of robots that left."""
        gone = set(names)
        for name in gone:
            self._queue.pop(name, None)
        for link in [k for k in self._last_arrival if k[0] in gone or k[1] in gone]:
            del self._last_arrival[link]
