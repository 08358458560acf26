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

A node lists its parameters as :class:`Param` entries; :func:`declare_parameters` declares
each with a description, validates the start-up values (a bad one stops the node with a clear
reason) and refuses bad run-time changes with a reason the caller sees.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import re
import sys
import time
from typing import Any, Callable, Optional, Sequence

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy,
                       QoSProfile, QoSReliabilityPolicy)

#: Sensor streams (gps/fix, imu/data, odom, scan, detections): best effort, keep last 5.
SENSOR_QOS = qos_profile_sensor_data
#: Commands, goals and team topics: reliable, small depth, volatile.
RELIABLE_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=10,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.VOLATILE)
#: Latched-style topics (maps for late-joining viewers): reliable, transient local, depth 1.
LATCHED_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=1,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)

Validator = Callable[[Any], Optional[str]]


@dataclass(frozen=True)
class Param:
    """
    One node parameter: name, default, description and an optional validator.

    The validator returns None when the value is acceptable, else the reason it is not.
    """

    name: str
    default: Any
    description: str
    validator: Optional[Validator] = None
    read_only: bool = False


def in_range(low: float, high: float, *, low_open: bool = False) -> Validator:
    """Validate a finite number in [low, high] (or (low, high] with low_open)."""
    def check(value: Any) -> Optional[str]:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f'must be a number, got {value!r}'
        if not math.isfinite(value):
            return f'must be finite, got {value!r}'
        if value < low or value > high or (low_open and value == low):
            left = '(' if low_open else '['
            return f'must be in {left}{low}, {high}], got {value!r}'
        return None
    return check


def positive(value: Any) -> Optional[str]:
    """Validate a finite number > 0."""
    return in_range(0.0, math.inf, low_open=True)(value) if value != math.inf else 'must be finite'


def non_negative(value: Any) -> Optional[str]:
    """Validate a finite number >= 0."""
    return in_range(0.0, math.inf)(value) if value != math.inf else 'must be finite'


def boolean(value: Any) -> Optional[str]:
    """Validate true or false."""
    return None if isinstance(value, bool) else f'must be true or false, got {value!r}'


def one_of(*choices: str) -> Validator:
    """Validate a value among choices."""
    def check(value: Any) -> Optional[str]:
        return None if value in choices else f'must be one of {list(choices)}, got {value!r}'
    return check


def float_list(length: int) -> Validator:
    """Validate a list of exactly length finite numbers."""
    def check(value: Any) -> Optional[str]:
        try:
            items = [float(v) for v in value]
        except (TypeError, ValueError):
            return f'must be a list of {length} numbers, got {value!r}'
        if len(items) != length or not all(math.isfinite(v) for v in items):
            return f'must be a list of {length} finite numbers, got {value!r}'
        return None
    return check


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
        self._last[kind] = now
        self.logger.warning(text)
        return True


class ParameterError(RuntimeError):
    """A start-up parameter value was refused."""


def declare_parameters(node: Node, params: Sequence[Param],
                       on_change: Optional[Callable[[dict], None]] = None) -> dict:
    """
    Declare, validate and return the node's parameters as a {name: value} dict.

    Bad start-up values raise :class:`ParameterError`. Run-time changes are validated by the
    same rules and refused with a reason; accepted ones update the returned dict in place and
    then call on_change(changed) with the changed {name: value} items.
    """
    table = {p.name: p for p in params}
    values: dict = {}
    for p in params:
        descriptor = ParameterDescriptor(description=p.description, read_only=p.read_only)
        value = node.declare_parameter(p.name, p.default, descriptor).value
        if isinstance(p.default, float) and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        reason = p.validator(value) if p.validator else None
        if reason:
            raise ParameterError(f"parameter '{p.name}' {reason}")
        values[p.name] = value

    def validate(changes) -> SetParametersResult:
        for change in changes:
            p = table.get(change.name)
            if p is None or p.validator is None:
                continue
            value = change.value
            if isinstance(p.default, float) and isinstance(value, int):
                value = float(value)
            reason = p.validator(value)
            if reason:
                return SetParametersResult(successful=False,
                                           reason=f"parameter '{change.name}' {reason}")
        return SetParametersResult(successful=True)

    def apply(changes) -> None:
        changed = {}
        for change in changes:
            if change.name in table:
                value = change.value
                if isinstance(table[change.name].default, float) and isinstance(value, int):
                    value = float(value)
                values[change.name] = value
                changed[change.name] = value
        if changed and on_change is not None:
            on_change(changed)

    node.add_on_set_parameters_callback(validate)
    node.add_post_set_parameters_callback(apply)
    return values


def add_combination_check(node: Node, values: dict, build: Callable[[dict], Any]) -> None:
    """
    Refuse run-time changes that make the parameters inconsistent as a whole.

    build(proposed) gets the current values with the changes applied (ints coerced to float
    where the current value is a float) and raises ValueError or TypeError with the reason
    when the combination is invalid (e.g. a config dataclass's validate()).
    """
    def check(changes) -> SetParametersResult:
        proposed = dict(values)
        for change in changes:
            if change.name in proposed:
                value = change.value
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


def spin_nodes(nodes: Sequence[Node]) -> None:
    """Spin nodes on one executor until shutdown (SIGINT or SIGTERM), then destroy them."""
    executor = rclpy.executors.SingleThreadedExecutor()
    for node in nodes:
        executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # SIGINT/SIGTERM shut the context down while a callback was publishing or the
        # executor was taking a message (RCLError: context invalid): that is a normal stop.
        # The same error while the context is still valid is a real fault: raise it.
        if rclpy.ok():
            raise
    finally:
        for node in nodes:
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()


def run_node(factory: Callable[[], Node], args: Optional[list] = None) -> int:
    """
    Console-script main(): init rclpy, build the node, spin it, exit cleanly on SIGINT.

    A refused start-up parameter is reported on stderr and gives exit code 2.
    """
    rclpy.init(args=args)
    try:
        node = factory()
    except ParameterError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    spin_nodes([node])
    return 0
