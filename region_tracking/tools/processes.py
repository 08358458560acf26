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

A ROS process is stopped with SIGINT, then SIGTERM, then SIGKILL. Only SIGKILL leaves Fast
DDS shared memory behind in /dev/shm: a segment (``fastrtps_<16 hex>`` and its ``_el`` lock)
or a port (``fastrtps_port<N>``, its ``_el`` / ``_sl`` lock and ``sem.fastrtps_port<N>_mutex``).
:func:`remove_orphan_shm` removes such leftovers whole, by the rule of ``fastdds shm clean``:
a live owner holds a lock on the lock file, so a set whose lock files nobody holds, and whose
files no live process has open or mapped, is a dead process's.
"""

from __future__ import annotations

import fcntl
import os
import re
import signal
import subprocess
from typing import Optional

SHM_DIR = '/dev/shm'
_SEGMENT = re.compile(r'^fastrtps_[0-9a-z]{16}$')
_PORT = re.compile(r'^fastrtps_port\d{1,5}$')


def stop_process(popen: subprocess.Popen, grace: float = 10.0) -> Optional[int]:
    """Stop popen: SIGINT, then SIGTERM, then SIGKILL (+ shm clean-up); return its exit code."""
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
        remove_orphan_shm()
    return popen.returncode


def _files_in_use() -> set:
    """Paths under /dev/shm that a live process has open or mapped."""
    held = set()
    for pid in filter(str.isdigit, os.listdir('/proc')):
        try:
            for fd in os.listdir(f'/proc/{pid}/fd'):
                held.add(os.readlink(f'/proc/{pid}/fd/{fd}'))
        except OSError:
            continue
        # Fast DDS keeps only the lock files open; segments and ports are only mmapped
        try:
            with open(f'/proc/{pid}/maps', encoding='utf-8', errors='replace') as maps:
                held.update(line.split(None, 5)[5].strip() for line in maps
                            if SHM_DIR + '/' in line and len(line.split(None, 5)) == 6)
        except OSError:
            continue
    return held


def _locked(path: str) -> bool:
    """Return True if some process holds a lock on path (False if it is free or absent)."""
    try:
        with open(path, 'rb') as lock_file:
            fcntl.flock(lock_file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return False
    except FileNotFoundError:
        return False
    except OSError:
        return True


def _set_name(name: str) -> str:
    """Return the segment or port a Fast DDS file belongs to ('sem.X_mutex', 'X_el' -> 'X')."""
    if name.startswith('sem.') and name.endswith('_mutex'):
        return name[4:-6]
    if name.endswith(('_el', '_sl')):
        return name[:-3]
    return name


def orphan_shm_sets(names: list, held: set) -> list:
    """Group Fast DDS file names into segment / port sets; return the dead owners' (paths)."""
    sets: dict = {}
    for name in names:
        base = _set_name(name)
        if _SEGMENT.match(base) or _PORT.match(base):
            sets.setdefault(base, []).append(os.path.join(SHM_DIR, name))
    orphans = []
    for base in sorted(sets):
        paths = sorted(sets[base])
        locks = [p for p in paths if p.endswith(('_el', '_sl'))]
        if any(p in held for p in paths) or any(_locked(p) for p in locks):
            continue
        orphans.append(paths)
    return orphans


def remove_orphan_shm() -> int:
    """Remove the Fast DDS shared memory of dead processes (whole sets); return files removed."""
    try:
        names = [n for n in os.listdir(SHM_DIR) if n.startswith(('fastrtps_', 'sem.fastrtps_'))]
    except FileNotFoundError:
        return 0
    removed = 0
    for paths in orphan_shm_sets(names, _files_in_use()):
        for path in paths:
            try:
                os.unlink(path)
                removed += 1
            except OSError:
                pass
    return removed
