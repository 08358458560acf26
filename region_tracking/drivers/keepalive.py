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
The keep-alive clock: one thread that calls a function at a fixed rate, on time.

An executor timer reaches its callback through the executor's own Python (waking, building
the ready list, dispatching), and every step of it can wait for the GIL while the planner or
message conversion runs in another thread: in `robot --with-driver` that made the command
frames 9-30 ms late at p99 (docs/performance.md). :class:`KeepAliveThread` sleeps until each
deadline and calls ``tick`` at once: one wait for the GIL (at most the interpreter's switch
interval while other threads run Python) and the few lines of ``tick``. Deadlines are fixed
(``start + k * period``), so a late tick does not shift the next ones; deadlines missed by
more than a period are skipped, not caught up in a burst. The tick can read the deadline it
serves (:attr:`KeepAliveThread.deadline`) and the next one
(:attr:`KeepAliveThread.next_deadline`), to prepare its next work ahead of time.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from typing import Callable, Optional

#: The interpreter hands the GIL to a waiting thread at least this often while the keep-alive
#: runs (s; Python's default is 0.005): the bound on how late a tick can start while other
#: threads run Python code (0.5 ms: p99 1.5 ms late against 5.7 ms at the default, measured
#: beside a 1 km planning loop).
SWITCH_INTERVAL = 0.0005
#: Real-time (SCHED_FIFO) priority asked for the thread, as ros2_control asks for its loop;
#: without the privilege (CAP_SYS_NICE, or an rtprio limit) the nice value below is asked,
#: and without that the thread keeps the default. The thread sleeps between ticks, so it
#: takes a few tenths of a millisecond of a core per tick whatever its priority.
RT_PRIORITY = 10
#: Nice value asked when real-time scheduling is refused.
NICE = -10


def shorten_switch_interval(interval: float) -> None:
    """Make the interpreter hand the GIL over at least every interval s (never longer)."""
    sys.setswitchinterval(min(sys.getswitchinterval(), interval))


def raise_thread_priority(rt_priority: Optional[int], nice: int) -> str:
    """
    Ask for SCHED_FIFO rt_priority for the calling thread (None: do not), else nice.

    Return what was granted: 'SCHED_FIFO <p>', 'nice <n>' or 'default' (neither permitted,
    or not Linux). Both calls act on the calling thread only (pid 0, the native thread id).
    """
    if rt_priority is not None:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(rt_priority))
            return f'SCHED_FIFO {rt_priority}'
        except (AttributeError, OSError):
            pass                 # not permitted (or not Linux)
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), nice)
        return f'nice {nice}'
    except (AttributeError, OSError):
        return 'default'


class KeepAliveThread:
    """Call tick() every period s from a thread of its own until stop()."""

    def __init__(self, period: float, tick: Callable[[], None], name: str = 'keepalive',
                 on_error: Optional[Callable[[BaseException], None]] = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        """Tick every period s; an exception from tick goes to on_error and the clock goes on."""
        if not period > 0.0:
            raise ValueError(f'period must be > 0, got {period}')
        self.period = float(period)
        self.tick = tick
        self.name = name
        self.on_error = on_error or (lambda error: None)
        self.clock = clock
        self.ticks = 0
        self.skipped = 0
        self.max_late = 0.0
        #: the deadline of the tick under way, or of the last one (None before the first):
        #: after periods slept through, the last of them
        self.deadline: Optional[float] = None
        #: the deadline of the next tick (None until started); a tick after it if the thread
        #: sleeps through it
        self.next_deadline: Optional[float] = None
        #: 'SCHED_FIFO 10', 'nice -10' or 'default': what the thread got (once started)
        self.scheduling = 'not started'
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None

    @property
    def running(self) -> bool:
        """Return True while the thread runs."""
        return self._thread is not None and self._thread.is_alive()

    def start(self) -> None:
        """Start the thread (once) and shorten the interpreter's switch interval."""
        if self._thread is not None:
            return
        shorten_switch_interval(SWITCH_INTERVAL)
        self._thread = threading.Thread(target=self._run, name=self.name, daemon=True)
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        """Stop ticking and wait for the thread (a tick under way is finished first)."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def _run(self) -> None:
        self.scheduling = raise_thread_priority(RT_PRIORITY, NICE)
        start = self.clock()
        k = 1
        self.next_deadline = start + k * self.period
        while not self._stop.is_set():
            deadline = start + k * self.period
            delay = deadline - self.clock()
            if delay > 0.0 and self._stop.wait(delay):
                break
            late = self.clock() - deadline
            if late > self.period:  # asleep through whole periods: skip them
                missed = int(late // self.period)
                self.skipped += missed
                k += missed
                deadline = start + k * self.period
            else:
                self.max_late = max(self.max_late, late)
            k += 1
            # the same expression as the deadline of the next pass: equal floats
            self.deadline, self.next_deadline = deadline, start + k * self.period
            self.ticks += 1
            try:
                self.tick()
            except Exception as error:  # noqa: B902 - the clock must outlive a bad tick
                self.on_error(error)
