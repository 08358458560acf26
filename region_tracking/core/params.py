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
One declaration per parameter: a dataclass field that carries its own description and range.

A core configuration dataclass declares each parameter once::

    @dataclass
    class VfhConfig:
        max_speed: float = param(0.8, 'Top forward speed.', unit='m/s', low=0.0, high=5.0,
                                 low_open=True)
        mode: str = param('fast', 'How to drive.', choices=('fast', 'safe'))

From that one declaration, :func:`specs` gives the :class:`ParamSpec` list that the ROS node
declares (with its range visible to ``ros2 param describe``), validates start-up and run-time
values with (:func:`check`), and that the config files and docs/parameters.md are generated
from. No rclpy here.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, is_dataclass, MISSING
import math
from typing import Any, Callable, Optional, Sequence

#: Key of the ParamSpec inside a dataclass field's metadata.
META_KEY = 'region_tracking.param'


@dataclass(frozen=True)
class ParamSpec:
    """
    Everything about one parameter: default, description, unit, range or choices.

    ``low``/``high`` bound numbers (each element for a list); ``low_open`` excludes ``low``;
    ``choices`` lists the allowed values; ``length`` fixes a list's length; ``special``
    values are accepted besides the range (e.g. -1 = unlimited); ``non_empty`` refuses a blank
    string; ``excluded`` lists refused values (e.g. a frame name that is taken).
    """

    name: str
    default: Any
    description: str
    unit: str = ''
    low: Optional[float] = None
    high: Optional[float] = None
    low_open: bool = False
    choices: Optional[tuple] = None
    read_only: bool = False
    length: Optional[int] = None
    special: tuple = ()
    non_empty: bool = False
    excluded: tuple = ()

    @property
    def kind(self) -> type:
        """Python type of the value: bool, int, float, str or list."""
        if isinstance(self.default, (list, tuple)):
            return list
        return type(self.default)

    def range_text(self) -> str:
        """Return the allowed values in words, e.g. '(0, 5]', 'one of [a, b]', '' when free."""
        if self.choices is not None:
            return 'one of [' + ', '.join(str(c) for c in self.choices) + ']'
        if self.low is None and self.high is None:
            return ''
        left = '(' if self.low_open else '['
        low = '-inf' if self.low is None else f'{self.low:g}'
        high = 'inf' if self.high is None else f'{self.high:g}'
        text = f'{left}{low}, {high}]'
        if self.special:
            text += ' or ' + ', '.join(f'{s:g}' for s in self.special)
        return text

    def with_default(self, default: Any) -> 'ParamSpec':
        """Return the same spec with another default (a node that overrides one)."""
        return ParamSpec(**{**self.__dict__, 'default': default})


def param(default: Any, description: str, *, unit: str = '', low: Optional[float] = None,
          high: Optional[float] = None, low_open: bool = False,
          choices: Optional[Sequence] = None, read_only: bool = False,
          length: Optional[int] = None, special: Sequence[float] = (),
          non_empty: bool = False, excluded: Sequence = ()) -> Any:
    """Declare a dataclass field as a parameter (see :class:`ParamSpec` for the arguments)."""
    spec = {'description': description, 'unit': unit, 'low': low, 'high': high,
            'low_open': low_open, 'choices': tuple(choices) if choices is not None else None,
            'read_only': read_only, 'length': length, 'special': tuple(special),
            'non_empty': non_empty, 'excluded': tuple(excluded)}
    if isinstance(default, (list, tuple)):
        value = tuple(default)
        return field(default_factory=lambda: value if isinstance(default, tuple)
                     else list(value), metadata={META_KEY: spec})
    return field(default=default, metadata={META_KEY: spec})


def specs(config: Any) -> list[ParamSpec]:
    """Return the ParamSpecs of a config dataclass (class or instance), in declaration order."""
    if not is_dataclass(config):
        raise TypeError(f'{config!r} is not a dataclass')
    instance = config if not isinstance(config, type) else None
    result = []
    for f in fields(config):
        meta = f.metadata.get(META_KEY)
        if meta is None:
            continue
        if instance is not None:
            default = getattr(instance, f.name)
        elif f.default is not MISSING:
            default = f.default
        else:
            default = f.default_factory()  # type: ignore[misc,operator]
        if isinstance(default, tuple):
            default = list(default)
        result.append(ParamSpec(name=f.name, default=default, **meta))
    return result


def coerce(spec: ParamSpec, value: Any) -> Any:
    """Return value with whole numbers turned into floats where the parameter is a float."""
    if isinstance(value, bool):
        return value
    if spec.kind is float and isinstance(value, int):
        return float(value)
    if spec.kind is list and isinstance(value, (list, tuple)):
        floats = bool(spec.default) and all(isinstance(v, float) for v in spec.default)
        if floats:
            return [float(v) if isinstance(v, int) and not isinstance(v, bool) else v
                    for v in value]
        return list(value)
    return value


def _number_reason(spec: ParamSpec, value: Any) -> Optional[str]:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f'must be a number, got {value!r}'
    if not math.isfinite(value):
        return f'must be finite, got {value!r}'
    if value in spec.special:
        return None
    too_low = spec.low is not None and (value < spec.low or (spec.low_open and value == spec.low))
    too_high = spec.high is not None and value > spec.high
    if too_low or too_high:
        return f'must be in {spec.range_text()}{" " + spec.unit if spec.unit else ""}, ' \
               f'got {value!r}'
    return None


def check(spec: ParamSpec, value: Any) -> Optional[str]:
    """Return None when value is acceptable for spec, else the reason it is not."""
    value = coerce(spec, value)
    if spec.excluded and value in spec.excluded:
        return f'must not be {value!r}'
    if spec.choices is not None:
        if value not in spec.choices:
            return f'must be one of {list(spec.choices)}, got {value!r}'
        return None
    kind = spec.kind
    if kind is bool:
        return None if isinstance(value, bool) else f'must be true or false, got {value!r}'
    if kind is str:
        if not isinstance(value, str):
            return f'must be a string, got {value!r}'
        return 'must not be empty' if spec.non_empty and not value.strip() else None
    if kind in (int, float):
        if kind is int and not (isinstance(value, int) and not isinstance(value, bool)):
            return f'must be a whole number, got {value!r}'
        return _number_reason(spec, value)
    if kind is list:
        if not isinstance(value, (list, tuple)):
            return f'must be a list, got {value!r}'
        if spec.length is not None and len(value) != spec.length:
            return f'must be a list of {spec.length} values, got {value!r}'
        if spec.default and isinstance(spec.default[0], str):
            bad = [v for v in value if not isinstance(v, str)]
            return f'must be a list of strings, got {value!r}' if bad else None
        for item in value:
            reason = _number_reason(spec, item)
            if reason:
                return f'element {reason}'
        return None
    return None


def validate(config: Any) -> None:
    """Raise ValueError naming the first field of config whose value is out of its range."""
    for spec in specs(config):
        reason = check(spec, getattr(config, spec.name))
        if reason:
            raise ValueError(f'{spec.name} {reason}')


def include(source: type) -> Callable[[type], type]:
    """
    Return a class decorator (under ``@dataclass``) appending source's param() fields.

    A node's config composes an algorithm's config this way: each parameter stays declared
    once, where the algorithm lives, and the node declares it under the same name. A name
    declared by both classes is refused.
    """
    def add(cls: type) -> type:
        annotations = cls.__dict__.get('__annotations__', {})
        for f in fields(source):
            if META_KEY not in f.metadata:
                continue
            if f.name in annotations:
                raise ValueError(f'{cls.__name__}.{f.name} is declared by {source.__name__}')
            annotations[f.name] = f.type if isinstance(f.type, str) else f.type.__name__
            if f.default is not MISSING:
                value = field(default=f.default, metadata=f.metadata)
            else:
                value = field(default_factory=f.default_factory, metadata=f.metadata)
            setattr(cls, f.name, value)
        cls.__annotations__ = annotations
        return cls
    return add
