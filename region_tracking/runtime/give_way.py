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
Give way: a teardown that runs long yields the CPU to the threads it is waiting for.

The second half of the mitigation of :mod:`.affinity`. With every thread on one CPU, the
Fast DDS discovery callback that the participant deletion waits for still needs the
listener mutex the deleting thread keeps taking; a scheduler that lets the running thread
finish its slice (EEVDF, Linux 6.6 and later) mostly preempts that thread while it holds it.
:func:`run_giving_way` runs the work in a thread of its own and, while it runs past
:data:`AFTER` seconds, puts that thread at idle priority (``SCHED_IDLE``) in pulses: any
other thread of the process that is runnable, the callback among them, then takes the CPU at
once, and is woken the moment the mutex is released.

rclpy destroys a node with the GIL held, so no Python thread can watch the work: a small
shell process started beside it (``chrt``, util-linux) does, and is ended as soon as the work
returns; a teardown that ends in time costs one short-lived process. Where the policy cannot
be set back (an unprivileged process without ``RLIMIT_NICE``), the work thread keeps idle
priority to its end. No other thread is touched; where ``sh`` or ``chrt`` is missing nothing
is changed.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import threading
from typing import Callable, Optional

#: Seconds of work before the first pulse; seconds at idle priority per pulse, and between.
AFTER = 1.0
PULSE = 0.2
BETWEEN = 0.3

_WATCH = ('sleep {after}; '
          'while kill -0 {pid}; do '
          '{chrt} -i -p 0 {tid}; sleep {pulse}; {chrt} -o -p 0 {tid}; sleep {between}; '
          'done')


def watch_command(pid: int, thread_id: int, chrt: str) -> list[str]:
    """Return the argv of the shell process that pulses thread_id of pid at idle priority."""
    script = _WATCH.format(after=AFTER, pid=pid, chrt=chrt, tid=thread_id, pulse=PULSE,
                           between=BETWEEN)
    return ['sh', '-c', script]


def _start_watch(thread_id: int) -> Optional[subprocess.Popen]:
    chrt = shutil.which('chrt')
    if chrt is None or shutil.which('sh') is None:
        return None
    try:
        return subprocess.Popen(watch_command(os.getpid(), thread_id, chrt),
                                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)
    except OSError:
        return None


def _end(watch: subprocess.Popen) -> None:
    """End the watching shell and whatever it runs (its own session: one process group)."""
    try:
        os.killpg(watch.pid, signal.SIGKILL)
    except OSError:
        pass
    watch.wait()


def run_giving_way(work: Callable[[], None], enabled: bool = True) -> None:
    """Run work (in a thread of its own that gives way, when enabled); re-raise its error."""
    if not enabled:
        work()
        return
    raised: list = []
    started = threading.Event()
    go = threading.Event()

    def run() -> None:
        started.set()
        go.wait()
        try:
            work()
        except BaseException as error:     # handed to the caller
            raised.append(error)

    thread = threading.Thread(target=run, name='teardown', daemon=True)
    thread.start()
    started.wait()
    watch = _start_watch(thread.native_id) if thread.native_id is not None else None
    go.set()
    try:
        thread.join()
    finally:
        if watch is not None:
            _end(watch)
    if raised:
        raise raised[0]
