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
Stopping child ROS processes cleanly, shared by the sim_team launcher and the test harness.

A ROS process is stopped with SIGINT, then SIGTERM, then SIGKILL; only SIGKILL leaves Fast
DDS shared memory behind (/dev/shm/fastrtps_*), which :func:`remove_orphan_shm` removes.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from typing import Optional


def stop_process(popen: subprocess.Popen, grace: float = 10.0) -> Optional[int]:
    """Stop popen: SIGINT, then SIGTERM, then SIGKILL (+ shm clean-up); return its exit code."""
    started = time.time()
    for sig in (signal.SIGINT, signal.SIGTERM):
        if popen.poll() is not None:
            break
        popen.send_signal(sig)
        try:
            popen.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            continue
    if popen.poll() is None:
        popen.kill()
        popen.wait(timeout=grace)
        remove_orphan_shm(getattr(popen, 'started_at', started))
    return popen.returncode


def remove_orphan_shm(since: float) -> None:
    """Remove /dev/shm/fastrtps_* files made after since that no live process still uses."""
    try:
        names = [n for n in os.listdir('/dev/shm') if n.startswith(('fastrtps_', 'sem.fastrtps_'))]
    except FileNotFoundError:
        return
    held = set()
    for pid in filter(str.isdigit, os.listdir('/proc')):
        try:
            for fd in os.listdir(f'/proc/{pid}/fd'):
                held.add(os.readlink(f'/proc/{pid}/fd/{fd}'))
        except OSError:
            continue
        # Fast DDS keeps only the *_el lock files open; the segments and ports themselves
        # are only mmapped. Unlinking a live one cuts that process off from new peers.
        try:
            with open(f'/proc/{pid}/maps', encoding='utf-8', errors='replace') as maps:
                held.update(line.split(None, 5)[5].strip() for line in maps
                            if '/dev/shm/' in line and len(line.split(None, 5)) == 6)
        except OSError:
            continue
    for name in names:
        path = os.path.join('/dev/shm', name)
        try:
            if os.stat(path).st_mtime >= since - 1.0 and path not in held:
                os.unlink(path)
        except OSError:
            pass
