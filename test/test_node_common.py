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

"""Node helpers that need no running ROS: value checks and throttled warnings."""

import math

import pytest
from region_tracking.core.params import check, ParamSpec
from region_tracking.ros.throttle import ThrottledWarnings


def spec(default, **rule):
    """Return a ParamSpec with a rule, as a config field's param(...) makes it."""
    return ParamSpec('p', default, 'test', **rule)


def in_range(low, high, *, low_open=False):
    """Return the check of a float in [low, high] (or (low, high])."""
    return lambda value: check(spec(0.5, low=low, high=high, low_open=low_open), value)


def positive(value):
    """Check a finite number > 0 (the old validator's cases, now a spec's rule)."""
    return check(spec(1.0, low=0.0, high=math.inf, low_open=True), value)


def one_of(*choices):
    """Return the check of a choice."""
    return lambda value: check(spec(choices[0], choices=choices), value)


def float_list(length):
    """Return the check of a list of length finite numbers."""
    return lambda value: check(spec([0.0] * length, length=length), value)


class FakeLogger:
    """Collect warnings."""

    def __init__(self):
        self.lines = []

    def warning(self, text):
        self.lines.append(text)


def test_each_kind_of_warning_is_throttled_on_its_own():
    logger = FakeLogger()
    warn = ThrottledWarnings(logger, period=60.0)
    assert warn('scan 0.31 s old: stopping')
    assert not warn('scan 0.52 s old: stopping')          # same kind, other numbers
    assert warn('goal_pose in frame odom: dropped')       # another kind still gets through
    assert warn('x', key='a') and not warn('y', key='a') and warn('y', key='b')
    assert logger.lines == ['scan 0.31 s old: stopping', 'goal_pose in frame odom: dropped',
                            'x', 'y']


def test_warning_repeats_after_the_period():
    logger = FakeLogger()
    warn = ThrottledWarnings(logger, period=0.0)
    assert warn('again') and warn('again')
    assert len(logger.lines) == 2


@pytest.mark.parametrize('value, ok', [(1.0, True), (0.0, False), (-1.0, False),
                                       (math.nan, False), (math.inf, False), (True, False),
                                       ('1', False)])
def test_positive(value, ok):
    assert (positive(value) is None) == ok


def test_in_range_one_of_float_list():
    assert in_range(0.0, 1.0)(0.5) is None and in_range(0.0, 1.0)(1.5)
    assert in_range(0.0, 1.0, low_open=True)(0.0)
    assert one_of('a', 'b')('a') is None and 'must be one of' in one_of('a', 'b')('c')
    assert float_list(2)([1, 2.5]) is None
    assert float_list(2)([1.0]) and float_list(2)([1.0, math.nan]) and float_list(2)('ab')
