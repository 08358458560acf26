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
How a process ends once torn down: at once, with its exit code (``os._exit``).

Python's own finalization (module teardown and garbage collection of numpy, scipy and
rclpy) holds no ROS resource and costs about 0.8 s of CPU per process, which with
`ros2 launch` stopping a whole team on 2 busy cores took more than the stop deadline. Under
`ros2 launch` a stopped process first waits (up to :data:`LAUNCH_LINGER` s) for launch's own
stop signal: launch signals a child it still believes running through
``Popen.send_signal``, whose ``poll()`` reaps a child that has just exited, and asyncio's
child watcher then reports "exit code 255" for a clean exit.
"""

from __future__ import annotations

import os
import sys
from typing import Optional

from region_tracking.runtime.stop import StopRequest

#: Under `ros2 launch`, the longest wait after the teardown for launch's own stop signal, s.
LAUNCH_LINGER = 2.0


def finish(code: int, args: Optional[list], stop: Optional[StopRequest] = None) -> int:
    """
    Return code, or, for a process's own main() (args None), end the process with it now.

    Only after a complete teardown (the executor, every node and the context are gone): the
    interpreter's own finalization is skipped, the standard streams are flushed first.
    Called with arguments (tests, embedding), main() returns the code instead.
    """
    if args is not None:
        return code
    if stop is not None and stop.requested.is_set() and not stop.repeated.is_set() \
            and parent_is_launch():
        stop.repeated.wait(LAUNCH_LINGER)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


def parent_is_launch() -> bool:
    """Return True if this process's parent is a launch process (`ros2 launch ...`)."""
    try:
        with open(f'/proc/{os.getppid()}/cmdline', 'rb') as handle:
            words = handle.read().split(b'\0')
    except OSError:
        return False
    return b'launch' in words or any(
        word.endswith((b'.launch.py', b'.launch.xml', b'.launch.yaml')) for word in words)
