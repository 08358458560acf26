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
Plumbing shared by every node: declared and validated parameters, QoS profiles, main().

A node declares its parameters from core config dataclasses (``param(...)`` fields, see
region_tracking.core.params) with :func:`declare_parameters`: each gets a descriptor with its
description, unit and range, the start-up values are validated (a bad one stops the node with
a clear reason, exit code 2) and bad run-time changes are refused with a reason the caller
sees. :func:`add_combination_check` adds a config's cross-field rules.
"""

from __future__ import annotations

import array
from dataclasses import fields, is_dataclass
import faulthandler
import math
import os
import re
import signal
import sys
import threading
import time
from typing import Any, Callable, Optional, Sequence, Union

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy,
                       QoSProfile, QoSReliabilityPolicy)
from region_tracking.core.params import check, coerce, ParamSpec, specs
from region_tracking.nodes import exit_deadline
from region_tracking.nodes.lean_executor import LeanExecutor

# QoS per REP 2003: sensor drivers (the RMP driver, the sim's sensors) publish with the
# default profile (reliable, volatile), so a default-QoS subscriber (many tools, Nav2) gets
# the data; consumers subscribe with the sensor-data profile (best effort matches a reliable
# publisher too); maps are reliable and transient local.
#: Subscribing to sensor streams (gps/fix, imu/data, odom, scan, detections): best effort.
SENSOR_QOS = qos_profile_sensor_data
#: Publishing sensor streams (drivers, sim sensors): the default profile, reliable, depth 10.
DRIVER_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=10,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.VOLATILE)
#: Commands, goals and team topics: reliable, small depth, volatile.
RELIABLE_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=10,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.VOLATILE)
#: Latched-style topics (maps for late-joining viewers): reliable, transient local, depth 1.
LATCHED_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=1,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
#: Maps (planner/urgency, planner/utility): REP 2003's map profile, the latched one.
MAP_QOS = LATCHED_QOS

_NUMBERS = re.compile(r'[-+]?\d[\d.e+-]*')


class ThrottledWarnings:
    """
    Log each kind of warning at most once per period.

    rclpy's throttle_duration_sec throttles per call site, so one shared warn() helper would
    let one kind of warning silence another. Here the kind is the text with its numbers
    masked (or an explicit key), timed on the steady clock.
    """

    def __init__(self, logger, period: float = 5.0):
        self.logger = logger
        self.period = period
        self._last: dict = {}

    def __call__(self, text: str, key: Optional[str] = None) -> bool:
        """Log text as a warning unless its kind was logged less than period ago."""
        kind = _NUMBERS.sub('#', text) if key is None else key
        now = time.monotonic()
        if now - self._last.get(kind, -math.inf) < self.period:
            return False
        if len(self._last) >= 1000:     # kinds named after peers: keep only the live ones
            self._last = {k: t for k, t in self._last.items() if now - t < self.period}
        self._last[kind] = now
        self.logger.warning(text)
        return True


class ParameterError(RuntimeError):
    """A start-up parameter value was refused."""


Source = Union[type, object, Sequence[ParamSpec]]


def param_specs(*sources: Source) -> list[ParamSpec]:
    """
    Return the ParamSpecs of sources: config dataclasses (class or instance) or spec lists.

    A later source's spec of the same name replaces an earlier one (a node overriding a
    default); the order is that of first appearance.
    """
    result: dict[str, ParamSpec] = {}
    for source in sources:
        for spec in specs(source) if is_dataclass(source) else list(source):
            result[spec.name] = spec
    return list(result.values())


def descriptor(spec: ParamSpec) -> ParameterDescriptor:
    """
    Return the ParameterDescriptor of spec: description with unit and range, read-only, range.

    ROS ranges are closed intervals: an open or special-valued range gets the closest closed
    one (the exact rule is in additional_constraints and is enforced by :func:`check`). List
    parameters carry their element range in the text only (ROS ranges are for scalars).
    """
    text = spec.description.rstrip()
    if spec.unit:
        text += f' Unit: {spec.unit}.'
    rule = spec.range_text()
    if rule:
        text += f' Range: {rule}.' if spec.choices is None else f' Allowed: {rule}.'
    if spec.length is not None:
        text += f' Length: {spec.length}.'
    result = ParameterDescriptor(description=text, read_only=spec.read_only,
                                 additional_constraints=rule)
    if spec.kind in (int, float) and spec.choices is None and \
            (spec.low is not None or spec.high is not None):
        low = -sys.float_info.max if spec.low is None else spec.low
        high = sys.float_info.max if spec.high is None else spec.high
        low = min([low, *spec.special])
        high = max([high, *spec.special])
        if spec.kind is int:
            from_value = int(math.ceil(low)) + (1 if spec.low_open and low == spec.low
                                                and float(low).is_integer() else 0)
            result.integer_range = [IntegerRange(from_value=from_value,
                                                 to_value=int(math.floor(high)), step=0)]
        else:
            result.floating_point_range = [FloatingPointRange(from_value=float(low),
                                                              to_value=float(high), step=0.0)]
    return result


def _plain(value: Any) -> Any:
    """Return a parameter value as a plain Python value (rclpy gives arrays as array.array)."""
    return list(value) if isinstance(value, array.array) else value


def _coerced_parameter(spec: Optional[ParamSpec], parameter: Parameter) -> Parameter:
    """Return parameter with whole numbers as floats where spec is a float (list)."""
    if spec is None:
        return parameter
    if spec.kind is float and parameter.type_ == Parameter.Type.INTEGER:
        return Parameter(parameter.name, Parameter.Type.DOUBLE, float(parameter.value))
    if spec.kind is list and parameter.type_ == Parameter.Type.INTEGER_ARRAY and \
            isinstance(coerce(spec, [0])[0], float):
        return Parameter(parameter.name, Parameter.Type.DOUBLE_ARRAY,
                         [float(v) for v in parameter.value])
    return parameter


def declare_parameters(node: Node, *sources: Source,
                       on_change: Optional[Callable[[dict], None]] = None) -> dict:
    """
    Declare the parameters of sources on node; return their values as a {name: value} dict.

    sources are core config dataclasses (their :func:`~region_tracking.core.params.param`
    fields) and/or lists of ParamSpec. Each parameter is declared with a ParameterDescriptor
    built by :func:`descriptor` (so ``ros2 param describe`` shows description, unit, range and
    read-only). Whole numbers are accepted for float parameters, at start-up (``-p rate:=2``,
    a YAML ``2``) and at run time (``ros2 param set ... 2``). A bad start-up value raises
    :class:`ParameterError` with the reason. A bad run-time value is refused with the reason
    from :func:`~region_tracking.core.params.check` (rclpy checks a descriptor's range before
    any on-set callback, with a terse message of its own; ours goes first). Accepted changes
    update the returned dict in place and then call on_change(changed) with the changed
    {name: value} items.
    """
    table = {spec.name: spec for spec in param_specs(*sources)}
    overrides = getattr(node, '_parameter_overrides', {})
    values: dict = {}
    for spec in table.values():
        value = spec.default
        if spec.name in overrides:
            value = coerce(spec, _plain(overrides[spec.name].value))
        reason = check(spec, value)
        if reason:
            raise ParameterError(f"parameter '{spec.name}' {reason}")
        try:
            declared = node.declare_parameter(spec.name, value, descriptor(spec),
                                              ignore_override=True).value
        except (InvalidParameterTypeException, InvalidParameterValueException,
                TypeError, ValueError) as error:
            raise ParameterError(f"parameter '{spec.name}': {error}") from error
        values[spec.name] = coerce(spec, _plain(declared))

    def coerce_changes(parameters: list) -> list:
        return [_coerced_parameter(table.get(p.name), p) for p in parameters]

    def refusal(parameters) -> Optional[SetParametersResult]:
        for p in parameters:
            spec = table.get(p.name)
            if spec is None or spec.read_only:
                continue
            reason = check(spec, _plain(p.value))
            if reason:
                return SetParametersResult(successful=False,
                                           reason=f"parameter '{p.name}' {reason}")
        return None

    def validate(parameters) -> SetParametersResult:
        return refusal(parameters) or SetParametersResult(successful=True)

    def apply(parameters) -> None:
        changed = {}
        for p in parameters:
            if p.name in table:
                values[p.name] = changed[p.name] = coerce(table[p.name], _plain(p.value))
        if changed and on_change is not None:
            on_change(changed)

    rclpy_apply = getattr(node, '_apply_descriptors', None)
    if rclpy_apply is not None:
        def apply_descriptors(parameters, descriptors, check_read_only=True):
            if check_read_only:      # a run-time change (declarations pass False)
                result = refusal(parameters)
                if result is not None:
                    return result
            return rclpy_apply(parameters, descriptors, check_read_only)
        node._apply_descriptors = apply_descriptors
    node.add_pre_set_parameters_callback(coerce_changes)
    node.add_on_set_parameters_callback(validate)
    node.add_post_set_parameters_callback(apply)
    return values


def config_from(config_class: type, values: dict) -> Any:
    """Return config_class built from the values of its fields among values (a node's dict)."""
    names = {f.name for f in fields(config_class)}
    return config_class(**{k: v for k, v in values.items() if k in names})


def validate_config(config_class: type) -> Callable[[dict], None]:
    """Return build(values) for :func:`add_combination_check`: config_class(...).validate()."""
    def build(values: dict) -> None:
        config_from(config_class, values).validate()
    return build


def add_combination_check(node: Node, values: dict, build: Callable[[dict], Any]) -> None:
    """
    Refuse run-time changes that make the parameters inconsistent as a whole.

    build(proposed) gets the current values with the changes applied (ints coerced to float
    where the current value is a float) and raises ValueError or TypeError with the reason
    when the combination is invalid (e.g. a config dataclass's validate()). The start-up
    values are checked at once: an invalid combination raises :class:`ParameterError`.
    """
    try:
        build(dict(values))
    except (ValueError, TypeError) as error:
        raise ParameterError(str(error)) from error

    def check(changes) -> SetParametersResult:
        proposed = dict(values)
        for change in changes:
            if change.name in proposed:
                value = _plain(change.value)
                if isinstance(proposed[change.name], float) and isinstance(value, int) \
                        and not isinstance(value, bool):
                    value = float(value)
                proposed[change.name] = value
        try:
            build(proposed)
        except (ValueError, TypeError) as error:
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(check)


#: How often a node on sim time without a (moving) /clock says so, s of steady time.
CLOCK_WARN_PERIOD = 5.0


def watch_clock(node: Node, period: float = CLOCK_WARN_PERIOD) -> None:
    """
    Make a node on sim time say (every period s) that no /clock came, or that it stopped.

    Without it a node on use_sim_time with no simulator or bag running only warns about the
    symptoms (no fresh pose, nothing to publish), if anything.
    """
    steady = Clock(clock_type=ClockType.STEADY_TIME)
    state = {'value': None, 'since': steady.now().nanoseconds * 1e-9}

    def check() -> None:
        if not node.get_parameter('use_sim_time').value:
            return
        now = node.get_clock().now().nanoseconds
        wall = steady.now().nanoseconds * 1e-9
        if now != state['value']:
            state['value'], state['since'] = now, wall
            if now != 0:
                return
        waited = wall - state['since']
        if waited < period:
            return
        if now == 0:
            node.get_logger().warning(
                f'use_sim_time is true but no /clock message came in {waited:.0f} s: waiting '
                'for a simulator (sim_world publish_clock) or `ros2 bag play --clock`')
        else:
            node.get_logger().warning(
                f'use_sim_time is true and /clock has not moved for {waited:.0f} s '
                f'(stuck at {now * 1e-9:.2f} s): is the simulator or bag paused?')

    node.create_timer(period, check, clock=steady)


#: Environment variable that picks the executor of every process: 'lean' (the default,
#: nodes/lean_executor.py, rclpy's Python wait set) or 'events' (rclpy's C++ EventsExecutor:
#: 0.6x the CPU, but a node on it did not exit after Ctrl-C under `ros2 launch` in 2 of 3 full
#: test runs, docs/performance.md).
EXECUTOR_ENV = 'REGION_TRACKING_EXECUTOR'
EXECUTOR_KINDS = ('lean', 'events')
DEFAULT_EXECUTOR = 'lean'
#: Longest time one spin_once of the EventsExecutor blocks before rclpy.ok() is checked, s.
SPIN_SLICE = 0.5
#: A process still cleaning up this long after a stop signal prints its threads' stacks, s
#: (`ros2 launch` escalates to SIGTERM after 5 s and SIGKILL after 10 s more).
STOP_STACKS_AFTER = 4.0
#: A process still cleaning up this long after a stop signal says so and exits with status 0
#: (nodes/exit_deadline.py: a middleware teardown hang holds the GIL), s; before the launch
#: files' SIGTERM at 20 s.
STOP_EXIT_AFTER = 10.0
#: The words a log is searched for to tell that a process ended by that deadline.
STOP_EXIT_MARK = 'clean-up still running'
STOP_EXIT_MESSAGE = ('[WARN] [{process}] ' + STOP_EXIT_MARK + ' {after:.0f} s after the stop '
                     'signal (pid {pid}; a DDS teardown hang, docs/reliability.md): exiting '
                     'with status 0 without it')


def make_executor():
    """
    Return the executor the package's processes spin on, by REGION_TRACKING_EXECUTOR.

    'lean' (default): :class:`LeanExecutor`. 'events': rclpy's EventsExecutor
    (rclpy.experimental; C++, no wait set rebuilt in Python at each wake-up: 0.6x the CPU of
    a robot process, docs/performance.md; opt-in, see EXECUTOR_ENV). Callbacks are guarded
    by the nodes themselves (:class:`~region_tracking.nodes.guard.GuardedNode`) on either.
    """
    kind = os.environ.get(EXECUTOR_ENV, DEFAULT_EXECUTOR).strip().lower() or DEFAULT_EXECUTOR
    if kind not in EXECUTOR_KINDS:
        print(f'[WARN] {EXECUTOR_ENV}={kind!r} is not one of {", ".join(EXECUTOR_KINDS)}: '
              f'using {DEFAULT_EXECUTOR}', file=sys.stderr)
        kind = DEFAULT_EXECUTOR
    if kind == 'lean':
        return LeanExecutor()
    from rclpy.experimental.events_executor import EventsExecutor
    return EventsExecutor()


#: Set once a stop signal came (StopRequest): threads that outlive the executor, such as the
#: RMP driver's keep-alive, read it to command zero at once instead of the last command.
STOPPING = threading.Event()


class StopRequest:
    """
    SIGINT and SIGTERM as a flag: the first asks the spin loop to stop, later ones are ignored.

    Installed once the executor exists, it replaces both rclpy's handler (which shuts the
    context down from the signal handler, while the main thread may be taking a message or
    publishing) and the EventsExecutor's own. The context is then shut down only at the end,
    in the main thread, after the executor and the nodes: no callback, take or publish can
    meet a half shut-down context, and a second Ctrl-C (a terminal's group plus `ros2 launch`
    forwarding it) cannot interrupt the clean-up.
    """

    def __init__(self) -> None:
        self.requested = False

    def install(self) -> None:
        """Handle SIGINT and SIGTERM from now on (main thread only; elsewhere: no-op)."""
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                signal.signal(sig, self._on_signal)
            except ValueError:  # not the main thread: rclpy's handling stays
                return

    def _on_signal(self, signum, frame) -> None:
        self.requested = True
        STOPPING.set()
        _ignore_stop_signals()
        # A clean-up that hangs prints every thread's stack once, so the cause can be read
        # from the log, and ends the process a little later (exit_deadline.py).
        faulthandler.dump_traceback_later(STOP_STACKS_AFTER, exit=False)
        for stream in (sys.stdout, sys.stderr):
            stream.flush()
        exit_deadline.arm(STOP_EXIT_AFTER, STOP_EXIT_MESSAGE.format(
            process=os.path.basename(sys.argv[0] or 'python'), pid=os.getpid(),
            after=STOP_EXIT_AFTER))


def _spin(executor, stop: StopRequest) -> None:
    """Spin in slices of SPIN_SLICE until a stop signal or the context shuts down."""
    # rclpy Jazzy's EventsExecutor is driven by spin_once here: its spin() did not run the
    # callbacks in our tests.
    while rclpy.ok() and not stop.requested:
        executor.spin_once(timeout_sec=SPIN_SLICE)


def spin_nodes(nodes: Sequence[Node], executor=None) -> None:
    """Spin nodes on one executor until SIGINT or SIGTERM, then destroy them and shut down."""
    # A failing callback is logged and skipped (nodes/guard.py GuardedNode); see make_executor.
    executor = make_executor() if executor is None else executor
    stop = StopRequest()
    try:
        stop.install()
        if nodes:
            watch_clock(nodes[0])  # one voice per process: its nodes share the /clock topic
        for node in nodes:
            executor.add_node(node)
        _spin(executor, stop)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # The context was shut down while a callback was publishing or a message was being
        # taken (SIGINT before our handler was installed): a normal stop. The same error while
        # the context is still valid is a real fault: raise it.
        if rclpy.ok():
            raise
    finally:
        _ignore_stop_signals()
        # The executor first: a spin cut short keeps handles of the nodes; destroy_node()
        # would wait on them.
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
        _ignore_stop_signals()  # try_shutdown puts back Python's handlers
        faulthandler.cancel_dump_traceback_later()


def _ignore_stop_signals() -> None:
    """Ignore SIGINT and SIGTERM from now on (the process is stopping anyway)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        try:
            signal.signal(sig, signal.SIG_IGN)
        except ValueError:  # not the main thread: nothing to do there
            pass


def run_node(factory: Callable[[], Node], args: Optional[list] = None) -> int:
    """
    Console-script main(): init rclpy, build the node, spin it, exit cleanly on SIGINT.

    A refused start-up parameter is reported on stderr and gives exit code 2.
    """
    rclpy.init(args=args)
    try:
        # made before the node: a Ctrl-C that lands while rclpy builds an executor leaves a
        # half-built one whose __del__ prints a traceback; at this point none comes yet
        executor = make_executor()
        node = factory()
    except ParameterError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        return stopped_while_starting()
    except RuntimeError:
        if rclpy.ok():  # the context is valid: a real fault while starting
            raise
        return stopped_while_starting()
    try:
        spin_nodes([node], executor)
    except (KeyboardInterrupt, ExternalShutdownException):  # before it could spin
        _ignore_stop_signals()
        node.destroy_node()
        return stopped_while_starting()
    return 0


def stopped_while_starting() -> int:
    """Finish a Ctrl-C (SIGINT/SIGTERM) that came while the nodes were being built: exit 0."""
    _ignore_stop_signals()
    rclpy.try_shutdown()
    _ignore_stop_signals()
    return 0
