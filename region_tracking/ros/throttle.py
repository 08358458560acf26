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


"""Throttled warnings per kind of message, for a node's bad-input log lines."""

from __future__ import annotations

import math
import re
import time
from typing import Optional

_NUMBERS = re.compile(r'[-+]?\d[\d.e+-]*')


class ThrottledWarnings:
    """
    Log each kind of warning at most once per period.

    rclpy's throttle_duration_sec throttles per call site, so one shared warn() helper would
    let one kind of warning silence another. Here the kind is the text with its numbers
    masked (or an explicit key), timed on the steady clock.
    """

    def __init__(self, logger, period: float = 5.0):
        self.logger = logger
        self.period = period
        self._last: dict = {}

    def __call__(self, text: str, key: Optional[str] = None, level: str = 'warning') -> bool:
        """Log text (level 'warning', 'error', 'info') unless its kind was logged < period ago."""
        kind = _NUMBERS.sub('#', text) if key is None else key
        now = time.monotonic()
        if now - self._last.get(kind, -math.inf) < self.period:
            return False
        if len(self._last) >= 1000:     # kinds named after peers: keep only the live ones
            self._last = {k: t for k, t in self._last.items() if now - t < self.period}
        self._last[kind] = now
        # one call line per severity: rclpy refuses two severities from one call site
        if level == 'error':
            self.logger.error(text)
        elif level == 'info':
            self.logger.info(text)
        else:
            self.logger.warning(text)
        return True
