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
How every process of the package runs: its executor, its stop signals, start-up and teardown.

- **Executor**: rclpy's C++ EventsExecutor (``rclpy.experimental``) by default; rclpy's
  SingleThreadedExecutor with ``REGION_TRACKING_EXECUTOR=single``. Callbacks are guarded by
  the nodes themselves (:class:`~region_tracking.nodes.guard.GuardedNode`), on either.
- **Signals**: rclpy is initialised with ``SignalHandlerOptions.NO`` (its public switch), so
  rclpy installs no C-level handler; :class:`StopRequest` handles SIGINT and SIGTERM from
  the moment rclpy is initialised: the first sets a flag that the spin loop reads (at most
  :data:`SPIN_SLICE` later), later ones are only noted. Nothing is shut down from a signal
  handler, so no take, publish or callback meets a half shut-down context, and a SIGTERM +
  SIGINT pair is one stop.
- **Teardown**, in the main thread, in this order: the executor is shut down, the nodes
  are removed from it and it is dropped (an EventsExecutor's queued events hold the nodes'
  handles: ``destroy_node()`` would wait for them for ever, spinning with the GIL held);
  then each node (the last one deletes the process's DDS participant, which closes its
  shared-memory ports before the process ends), then the context.
  A process's own main() (``main()`` with no arguments: console scripts, ``python -m``)
  then ends at once with its exit code (:func:`finish`): Python's finalization (module
  teardown and garbage collection of numpy, scipy and rclpy) holds no ROS resource, and
  costs about 0.8 s of CPU per process, which with `ros2 launch` stopping 13 processes on
  2 busy cores took more than the deadline below. Called with arguments (tests, embedding),
  main() returns the code instead.
- **Last resort**: a teardown that hangs in the middleware prints every thread's stack after
  :data:`STOP_STACKS_AFTER` s and ends the process after :data:`STOP_EXIT_AFTER` s with exit
  code :data:`~region_tracking.nodes.exit_deadline.DEADLINE_EXIT_CODE`
  (nodes/exit_deadline.py), never with 0.
"""

from __future__ import annotations

import contextlib
import faulthandler
import os
import signal
import sys
import threading
from typing import Callable, Iterator, Optional, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future
from region_tracking.nodes import exit_deadline
from region_tracking.nodes.clock_watch import watch_clock
from region_tracking.nodes.parameters import ParameterError

#: Environment variable that picks the executor of every process.
EXECUTOR_ENV = 'REGION_TRACKING_EXECUTOR'
#: 'events': rclpy's C++ EventsExecutor; 'single': rclpy's SingleThreadedExecutor.
EXECUTOR_KINDS = ('events', 'single')
DEFAULT_EXECUTOR = 'events'
#: Longest time one spin_once waits, or one slice of spinning runs, before the stop flag is
#: read, s.
SPIN_SLICE = 0.2
#: A process still cleaning up this long after a stop signal prints its threads' stacks, s
#: (`ros2 launch` escalates to SIGTERM after 5 s and SIGKILL after 10 s more).
STOP_STACKS_AFTER = 4.0
#: A process still cleaning up this long after a stop signal says so and exits with
#: exit_deadline.DEADLINE_EXIT_CODE, s; before the launch files' SIGTERM at 20 s.
STOP_EXIT_AFTER = 10.0
STOP_EXIT_MESSAGE = ('[ERROR] [{process}] ' + exit_deadline.EXIT_MARK + ' {after:.0f} s after '
                     'the stop signal (pid {pid}; a middleware teardown hang, '
                     'docs/reliability.md): exiting with code {code} without it')

#: Under `ros2 launch`, the longest wait after the teardown for launch's own stop signal, s.
LAUNCH_LINGER = 2.0

#: Set once a stop signal came: threads that outlive the executor, such as the RMP driver's
#: keep-alive, read it to command zero at once instead of the last command.
STOPPING = threading.Event()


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


class StopRequest:
    """SIGINT and SIGTERM as a flag: the first asks the spin loop to stop; later ones: noted."""

    def __init__(self, deadline: bool = True) -> None:
        """Make the flag; deadline False: no stacks at 4 s and no exit at 10 s (supervisors)."""
        self.deadline = deadline
        self.requested = threading.Event()
        #: Set by a second stop signal (`ros2 launch` forwarding its own, a second Ctrl-C).
        self.repeated = threading.Event()

    def install(self) -> None:
        """Handle SIGINT and SIGTERM from now on (main thread only; elsewhere: no-op)."""
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                signal.signal(sig, self._on_signal)
            except ValueError:  # not the main thread
                return

    def _on_signal(self, signum, frame) -> None:
        if self.requested.is_set():
            self.repeated.set()
            return
        self.requested.set()
        STOPPING.set()
        if not self.deadline:
            return
        # A clean-up that hangs prints every thread's stack once, so the cause can be read
        # from the log, and ends the process a little later with its own exit code.
        faulthandler.dump_traceback_later(STOP_STACKS_AFTER, exit=False)
        for stream in (sys.stdout, sys.stderr):
            stream.flush()
        exit_deadline.arm(STOP_EXIT_AFTER, STOP_EXIT_MESSAGE.format(
            process=os.path.basename(sys.argv[0] or 'python'), pid=os.getpid(),
            after=STOP_EXIT_AFTER, code=exit_deadline.DEADLINE_EXIT_CODE))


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


def spin_nodes(nodes: Sequence[Node], stop: StopRequest,
               done: Optional[Callable[[], bool]] = None, slices: bool = False) -> None:
    """
    Spin nodes on a new executor until a stop signal (or done()), then tear them down.

    slices True: spin in slices of :data:`SPIN_SLICE`
    (less CPU per message, the stop noticed up to a slice later) instead of one
    ``spin_once`` per callback (the stop noticed after the callback running then).
    """
    executor = make_executor()
    try:
        if nodes:   # one voice per process: its nodes share the /clock topic
            watch_clock(next((node for node in nodes if node.get_parameter('use_sim_time').value),
                             nodes[0]))
        for node in nodes:
            executor.add_node(node)
        # Slices: the loop's own Python runs 5 times a second instead of once per message
        # (hundreds a second in a robot). A new future that never completes for each slice:
        # rclpy's own executors add a done callback to the future at every call and never
        # take it back.
        while rclpy.ok() and not stop.requested.is_set() and not (done and done()):
            if slices:
                executor.spin_until_future_complete(Future(), timeout_sec=SPIN_SLICE)
            else:
                executor.spin_once(timeout_sec=SPIN_SLICE)
    except ExternalShutdownException:
        pass
    finally:
        try:
            executor.shutdown()
            for node in nodes:
                executor.remove_node(node)
        finally:
            # Drop the last reference before any node is destroyed: an EventsExecutor's
            # queued events keep the nodes' handles in use until it is gone, and
            # destroy_node() then waits for them for ever, holding the GIL.
            del executor
            teardown(nodes)


def teardown(nodes: Sequence[Node]) -> None:
    """
    Destroy the nodes (no executor holds them any more), shut the context down.

    The last node takes the DDS participant with it: Fast DDS closes its shared-memory
    ports and joins its threads, and the peers drop the participant at once. The process's
    threads share one CPU meanwhile (:func:`threads_on_one_cpu`). A process must not end
    with a live participant: a Fast DDS thread that holds a port's interprocess mutex, or is
    in the middle of a received message, when the process ends leaves that port locked, and
    every peer that writes to it then waits for the lock's timeout, again and again
    (docs/runtime.md#stops, cause 5).
    """
    try:
        with threads_on_one_cpu():
            for node in nodes:
                node.destroy_node()
    finally:
        rclpy.try_shutdown()
        faulthandler.cancel_dump_traceback_later()


@contextlib.contextmanager
def threads_on_one_cpu() -> Iterator[Optional[int]]:
    """
    Run the block with every thread of this process on one CPU (Linux); yield the CPU.

    For the teardown. Fast DDS 2.14 deletes a participant after
    ``DomainParticipant::set_listener(nullptr)``, which waits for the discovery callbacks in
    flight with a ``time_point::max()`` deadline. The wheels' build (glibc 2.28: no
    ``pthread_cond_clockwait``) turns that wait into a spin that takes the participant's
    listener mutex again at once each time round, and a callback woken on another CPU to
    take that mutex, to count itself out, can lose the race for ever (docs/runtime.md#stops,
    cause 4). On one CPU the callback runs only when the spinning thread is preempted,
    mostly outside the mutex, and then takes it. The CPU is picked by process id, so a team
    stopping at once is spread over the machine; the threads get their CPUs back after.
    """
    try:
        allowed: Optional[set] = os.sched_getaffinity(0)
    except (AttributeError, OSError):   # not Linux
        allowed = None
    if not allowed:
        yield None
        return
    cpu = sorted(allowed)[os.getpid() % len(allowed)]
    set_affinity_of_every_thread({cpu})
    try:
        yield cpu
    finally:
        set_affinity_of_every_thread(allowed)


def set_affinity_of_every_thread(cpus: set) -> None:
    """Let every thread of this process run only on cpus (Linux); what fails is skipped."""
    try:
        tasks = os.listdir('/proc/self/task')
    except OSError:             # no /proc
        return
    for task in tasks:
        try:
            os.sched_setaffinity(int(task), cpus)
        except OSError:         # a thread that has just ended, or cpus refused
            pass


def run_node(factory: Callable[[], Node], args: Optional[list] = None) -> int:
    """
    Console-script main(): init rclpy, build the node, spin it, exit 0 on SIGINT/SIGTERM.

    A refused start-up parameter is reported on stderr and gives exit code 2. A stop signal
    while the node is being built stops it as soon as it is built.
    """
    stop = init(args)
    try:
        node = factory()
    except ParameterError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        teardown([])
        return 2
    except BaseException:
        teardown([])
        raise
    spin_nodes([node], stop)
    return finish(0, args, stop)


def finish(code: int, args: Optional[list], stop: Optional[StopRequest] = None) -> int:
    """
    Return code, or, for a process's own main() (args None), end the process with it now.

    Only after a complete teardown (the executor, every node and the context are gone): the
    interpreter's own finalization is skipped, the standard streams are flushed first. Under
    `ros2 launch`, after a single stop signal, the process first waits up to
    :data:`LAUNCH_LINGER` s for launch's own: launch signals a child it still believes
    running through ``Popen.send_signal``, whose ``poll()`` reaps a child that has just
    exited, and asyncio's child watcher then reports "exit code 255" for a clean exit.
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
