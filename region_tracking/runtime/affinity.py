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
Teardown on one CPU: the mitigation for a livelock of the PyPI wheels' Fast DDS build.

Fast DDS 2.14 deletes a participant after ``DomainParticipant::set_listener(nullptr)``, which
waits for the discovery callbacks in flight with a ``time_point::max()`` deadline. A
``libfastrtps`` built against a C library without ``pthread_cond_clockwait`` (glibc < 2.30:
the PyPI wheels are built for glibc 2.28) has libstdc++ turn that wait into one on the system
clock, where the deadline overflows into the past: the wait returns at once and the loop
takes the participant's listener mutex again, which the callback in flight needs to count
itself out. On a busy machine that callback, woken on another CPU, can lose the race for
longer than the stop deadline (docs/reliability.md). With every thread of the process on one
CPU the callback runs whenever the spinning thread is preempted, mostly outside the mutex.

:func:`threads_on_one_cpu` does that for a block, only where it answers the fault: Fast DDS
is the RMW and its loaded library has no ``pthread_cond_clockwait`` (:func:`needed`), unless
:data:`SWITCH_ENV` says ``on`` or ``off``. Each thread gets back the CPUs it had before.
"""

from __future__ import annotations

import contextlib
import functools
import os
from typing import Iterator, Optional

#: Environment variable: ``auto`` (default: only for an affected Fast DDS build), ``on``,
#: ``off``.
SWITCH_ENV = 'REGION_TRACKING_TEARDOWN_ONE_CPU'
#: The libraries of Fast DDS 2.x and 3.x.
FASTDDS_LIBRARIES = (b'libfastrtps.so', b'libfastdds.so')
CLOCKWAIT_SYMBOL = b'pthread_cond_clockwait'


def loaded_fastdds_library(maps_path: str = '/proc/self/maps') -> Optional[str]:
    """Return the path of the Fast DDS library mapped into this process, or None."""
    try:
        with open(maps_path, 'rb') as maps:
            for line in maps:
                path = line.rstrip(b'\n').split(maxsplit=5)[-1]
                if any(name in path for name in FASTDDS_LIBRARIES):
                    return os.fsdecode(path)
    except OSError:
        pass
    return None


def library_has_clockwait(path: str) -> bool:
    """Return True if the shared library at path names pthread_cond_clockwait (dynsym)."""
    with open(path, 'rb') as library:
        return CLOCKWAIT_SYMBOL + b'\0' in library.read()


@functools.lru_cache(maxsize=1)
def _affected_build() -> bool:
    try:
        from rclpy.utilities import get_rmw_implementation_identifier
        if get_rmw_implementation_identifier() != 'rmw_fastrtps_cpp':
            return False
    except (ImportError, RuntimeError):
        return False
    path = loaded_fastdds_library()
    if path is None:
        return False
    try:
        return not library_has_clockwait(path)
    except OSError:
        return False


def needed(environ: Optional[dict] = None) -> bool:
    """Return True where the teardown should run on one CPU (SWITCH_ENV, else the build)."""
    setting = (os.environ if environ is None else environ).get(SWITCH_ENV, 'auto')
    setting = setting.strip().lower()
    if setting in ('1', 'on', 'true', 'yes'):
        return True
    if setting in ('0', 'off', 'false', 'no'):
        return False
    return _affected_build()


def thread_affinities() -> dict[int, set]:
    """Return {thread id: its CPUs} for every thread of this process (Linux; else {})."""
    try:
        tasks = os.listdir('/proc/self/task')
    except OSError:             # no /proc
        return {}
    affinities = {}
    for task in tasks:
        try:
            affinities[int(task)] = os.sched_getaffinity(int(task))
        except OSError:         # a thread that has just ended
            pass
    return affinities


def set_thread_affinities(affinities: dict[int, set]) -> None:
    """Give each thread its CPUs; a thread that has ended or a refused set is skipped."""
    for task, cpus in affinities.items():
        try:
            os.sched_setaffinity(task, cpus)
        except OSError:
            pass


@contextlib.contextmanager
def threads_on_one_cpu(enabled: Optional[bool] = None) -> Iterator[Optional[int]]:
    """
    Run the block with every thread of this process on one CPU; yield the CPU (or None).

    enabled None: :func:`needed` decides. The CPU is picked by process id among those the
    process may use, so a team stopping at once is spread over the machine. Threads started
    inside the block inherit the one CPU and keep it; the others get their own CPUs back.
    """
    if enabled is None:
        enabled = needed()
    try:
        allowed = os.sched_getaffinity(0) if enabled else set()
    except (AttributeError, OSError):   # not Linux
        allowed = set()
    before = thread_affinities() if allowed else {}
    if not before:
        yield None
        return
    cpu = sorted(allowed)[os.getpid() % len(allowed)]
    set_thread_affinities({task: {cpu} for task in before})
    try:
        yield cpu
    finally:
        set_thread_affinities(before)
