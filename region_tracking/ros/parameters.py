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
Parameters of a node, declared from core config dataclasses and validated.

A node declares its parameters from core config dataclasses (``param(...)`` fields, see
region_tracking.core.params) with :func:`declare_parameters`: each gets a descriptor with its
description, unit and range, the start-up values are validated (a bad one stops the node with
a clear reason, exit code 2) and bad run-time changes are refused with a reason the caller
sees. :func:`add_combination_check` adds a config's cross-field rules.
"""

from __future__ import annotations

import array
from dataclasses import fields, is_dataclass
import math
import sys
from typing import Any, Callable, cast, Optional, Sequence, Union

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node
from rclpy.parameter import Parameter
from region_tracking.core.params import check, coerce, ParamSpec, specs
from region_tracking.ros.start_overrides import start_up_overrides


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
        for spec in specs(source) if is_dataclass(source) else list(
                cast(Sequence[ParamSpec], source)):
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
    a YAML ``2``: :mod:`~region_tracking.ros.start_overrides`) and at run time (``ros2
    param set ... 2``: a pre-set callback). A bad start-up value raises
    :class:`ParameterError` with the reason. A bad run-time value is refused: outside the
    descriptor's closed range by rclpy itself, with its own message ("... out of range"),
    else with the reason from :func:`~region_tracking.core.params.check` (open bounds,
    special values, choices, lists). Accepted changes update the returned dict in place and
    then call on_change(changed) with the changed {name: value} items.
    """
    table = {spec.name: spec for spec in param_specs(*sources)}
    overrides = start_up_overrides(node)
    values: dict = {}
    for spec in table.values():
        value = spec.default
        if spec.name in overrides:
            value = coerce(spec, _plain(overrides[spec.name]))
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

    def validate(parameters) -> SetParametersResult:
        for p in parameters:
            spec = table.get(p.name)
            if spec is None or spec.read_only:
                continue
            reason = check(spec, _plain(p.value))
            if reason:
                return SetParametersResult(successful=False,
                                           reason=f"parameter '{p.name}' {reason}")
        return SetParametersResult(successful=True)

    def apply(parameters) -> None:
        changed = {}
        for p in parameters:
            if p.name in table:
                values[p.name] = changed[p.name] = coerce(table[p.name], _plain(p.value))
        if changed and on_change is not None:
            on_change(changed)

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
