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
Stop signals: rclpy without its signal handlers, SIGINT and SIGTERM as a flag.

rclpy is initialised with ``SignalHandlerOptions.NO`` (its public switch), so it installs no
C-level handler; :class:`StopRequest` handles SIGINT and SIGTERM from then on: the first sets
a flag that the spin loop reads, later ones are only noted. Nothing is shut down from a
signal handler, so no take, publish or callback meets a half shut-down context, and a
SIGTERM + SIGINT pair is one stop. The first signal also arms the last resort of
:mod:`.exit_deadline`: a teardown that hangs in the middleware prints every thread's stack
after :data:`STOP_STACKS_AFTER` s and ends the process after :data:`STOP_EXIT_AFTER` s with
exit code 124, never 0.
"""

from __future__ import annotations

import faulthandler
import os
import signal
import sys
import threading
from typing import Optional

import rclpy
from rclpy.signals import SignalHandlerOptions
from region_tracking.runtime import exit_deadline

#: A process still cleaning up this long after a stop signal prints its threads' stacks, s
#: (`ros2 launch` escalates to SIGTERM after 5 s and SIGKILL after 10 s more).
STOP_STACKS_AFTER = 4.0
#: A process still cleaning up this long after a stop signal says so and exits with
#: exit_deadline.DEADLINE_EXIT_CODE, s; before the launch files' SIGTERM at 20 s.
STOP_EXIT_AFTER = 10.0
STOP_EXIT_MESSAGE = ('[ERROR] [{process}] ' + exit_deadline.EXIT_MARK + ' {after:.0f} s after '
                     'the stop signal (pid {pid}; a middleware teardown hang, '
                     'docs/reliability.md): exiting with code {code} without it')

#: Set once a stop signal came: threads that outlive the executor, such as the RMP driver's
#: keep-alive, read it to command zero at once instead of the last command.
STOPPING = threading.Event()


class StopRequest:
    """SIGINT and SIGTERM as a flag: the first asks the spin loop to stop; later ones: noted."""

    def __init__(self, deadline: bool = True, stacks_after: float = STOP_STACKS_AFTER,
                 exit_after: float = STOP_EXIT_AFTER) -> None:
        """Make the flag; deadline False: no stacks and no deadline exit (supervisors)."""
        self.deadline = deadline
        self.stacks_after = stacks_after
        self.exit_after = exit_after
        self.requested = threading.Event()
        #: Set by a second stop signal (`ros2 launch` forwarding its own, a second Ctrl-C).
        self.repeated = threading.Event()

    def install(self) -> None:
        """Handle SIGINT and SIGTERM from now on (main thread only; elsewhere: no-op)."""
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                signal.signal(sig, self.on_signal)
            except ValueError:  # not the main thread
                return

    def on_signal(self, signum: int, frame=None) -> None:
        """Handle one stop signal: the first requests the stop, later ones are noted."""
        if self.requested.is_set():
            self.repeated.set()
            return
        self.requested.set()
        STOPPING.set()
        if not self.deadline:
            return
        # A clean-up that hangs prints every thread's stack once, so the cause can be read
        # from the log, and ends the process a little later with its own exit code.
        faulthandler.dump_traceback_later(self.stacks_after, exit=False)
        for stream in (sys.stdout, sys.stderr):
            stream.flush()
        exit_deadline.arm(self.exit_after, STOP_EXIT_MESSAGE.format(
            process=os.path.basename(sys.argv[0] or 'python'), pid=os.getpid(),
            after=self.exit_after, code=exit_deadline.DEADLINE_EXIT_CODE))


def init(args: Optional[list] = None, deadline: bool = True) -> StopRequest:
    """
    Initialise rclpy without its signal handlers; return the installed StopRequest.

    deadline False is for a supervisor of processes with deadlines of their own (sim_team):
    its stop waits for them, and may write a report after.
    """
    stop = StopRequest(deadline)
    stop.install()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    return stop
