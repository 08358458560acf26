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
A deadline on a stopping process's clean-up that holds even while the GIL is held.

Fast DDS (2.14, the PyPI Jazzy wheels) can deadlock inside a node's teardown when many
participants stop at once: a write of the graph update (``ros_discovery_info``) against its
discovery threads (eProsima/Fast-DDS#4203). rclpy calls that teardown with the GIL held, so no
Python thread or signal handler can run again; `ros2 launch` then SIGKILLs the node 45 s later.

:func:`arm` asks the C library for two POSIX timers (``timer_create`` with ``SIGEV_THREAD``)
whose expiry runs a C function in a new native thread, without the interpreter: the first
prints a message with ``puts`` (C stdout made unbuffered), the second calls ``_exit`` with
:data:`DEADLINE_EXIT_CODE`.
Armed only once a stop was asked for (runtime/stop.py StopRequest): by then the nodes have
stopped acting, the RMP keep-alive commands zero (STOPPING), and the operating system frees
what the teardown did not. Where the C library has no ``timer_create`` (not Linux) nothing is
armed and :func:`arm` returns False.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from typing import List, Optional

CLOCK_MONOTONIC = 1
SIGEV_THREAD = 2
_IONBF = 2
#: Time between the message and the exit, s (the message's native thread runs first).
EXIT_AFTER_MESSAGE = 0.2
#: The exit code of a process ended by the deadline: never 0, so a hang is never a clean
#: stop (124, as coreutils `timeout` exits when the command timed out).
DEADLINE_EXIT_CODE = 124
#: The words a log is searched for to tell that a process ended by its stop deadline.
EXIT_MARK = 'clean-up still running'


class _SigVal(ctypes.Union):
    _fields_ = [('sival_int', ctypes.c_int), ('sival_ptr', ctypes.c_void_p)]


class _SigEvThread(ctypes.Structure):
    _fields_ = [('function', ctypes.c_void_p), ('attribute', ctypes.c_void_p)]


class _SigEvUnion(ctypes.Union):
    _fields_ = [('pad', ctypes.c_int * 12), ('thread', _SigEvThread)]


class _SigEvent(ctypes.Structure):
    """struct sigevent of Linux (64 bytes)."""

    _fields_ = [('value', _SigVal), ('signo', ctypes.c_int), ('notify', ctypes.c_int),
                ('un', _SigEvUnion)]


class _TimeSpec(ctypes.Structure):
    _fields_ = [('tv_sec', ctypes.c_long), ('tv_nsec', ctypes.c_long)]


class _ITimerSpec(ctypes.Structure):
    _fields_ = [('it_interval', _TimeSpec), ('it_value', _TimeSpec)]


#: What must outlive arm(): the timer ids.
_KEPT: List[object] = []


def _libc() -> Optional[ctypes.CDLL]:
    """Return the C library that has timer_create (libc from glibc 2.34, else librt)."""
    for name in ('c', 'rt'):
        try:
            libc = ctypes.CDLL(ctypes.util.find_library(name))
        except (OSError, TypeError):
            continue
        if hasattr(libc, 'timer_create'):
            libc.timer_settime.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p,
                                           ctypes.c_void_p]
            return libc
    return None


def _timer(libc: ctypes.CDLL, after: float, function: str, value: _SigVal) -> bool:
    """Start a one-shot timer that calls libc's `function(value)` in a native thread."""
    event = _SigEvent()
    event.value = value
    event.notify = SIGEV_THREAD
    event.un.thread.function = ctypes.cast(getattr(libc, function), ctypes.c_void_p).value
    timer_id = ctypes.c_void_p()
    if libc.timer_create(CLOCK_MONOTONIC, ctypes.byref(event), ctypes.byref(timer_id)) != 0:
        return False
    seconds = max(after, 1e-3)
    spec = _ITimerSpec()
    spec.it_value.tv_sec = int(seconds)
    spec.it_value.tv_nsec = int((seconds - int(seconds)) * 1e9)
    if libc.timer_settime(timer_id, 0, ctypes.byref(spec), None) != 0:
        return False
    _KEPT.append(timer_id)
    return True


def arm(seconds: float, message: str, code: int = DEADLINE_EXIT_CODE) -> bool:
    """
    Print `message` and exit the process with `code` in `seconds`, whatever Python is doing.

    Return True if the timers are set. Meant for a process that is stopping anyway; never
    disarmed (the timers end with the process).
    """
    libc = _libc()
    if libc is None:
        return False
    try:
        stdout = ctypes.c_void_p.in_dll(libc, 'stdout')
        libc.setvbuf(stdout, None, _IONBF, 0)  # puts' line reaches the pipe before _exit
    except (ValueError, AttributeError):
        pass
    # A copy of the C library's own (strdup, never freed): it outlives the interpreter's
    # finalization, which may be what is still running when the timer fires.
    libc.strdup.restype = ctypes.c_void_p
    text = libc.strdup(message.encode('utf-8', 'replace'))
    if not text:
        return False
    said = _SigVal()
    said.sival_ptr = text
    if not _timer(libc, seconds, 'puts', said):
        return False
    status = _SigVal()
    status.sival_int = code
    return _timer(libc, seconds + EXIT_AFTER_MESSAGE, '_exit', status)
