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

"""The executor of every process: rclpy's C++ EventsExecutor, or its SingleThreadedExecutor."""

from __future__ import annotations

import os
import sys

from rclpy.executors import SingleThreadedExecutor

#: Environment variable that picks the executor of every process.
EXECUTOR_ENV = 'REGION_TRACKING_EXECUTOR'
#: 'events': rclpy's C++ EventsExecutor; 'single': rclpy's SingleThreadedExecutor.
EXECUTOR_KINDS = ('events', 'single')
DEFAULT_EXECUTOR = 'events'


def executor_kind() -> str:
    """Return the executor kind REGION_TRACKING_EXECUTOR asks for (a warning if unknown)."""
    kind = os.environ.get(EXECUTOR_ENV, DEFAULT_EXECUTOR).strip().lower() or DEFAULT_EXECUTOR
    if kind not in EXECUTOR_KINDS:
        print(f'[WARN] {EXECUTOR_ENV}={kind!r} is not one of {", ".join(EXECUTOR_KINDS)}: '
              f'using {DEFAULT_EXECUTOR}', file=sys.stderr)
        kind = DEFAULT_EXECUTOR
    return kind


def make_executor(context=None):
    """Return a new executor of the kind REGION_TRACKING_EXECUTOR asks for (default events)."""
    if executor_kind() == 'single':
        return SingleThreadedExecutor(context=context)
    from rclpy.experimental import EventsExecutor
    return EventsExecutor(context=context)
