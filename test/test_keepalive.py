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

"""The keep-alive clock (drivers/keepalive.py): ticks, failing ticks, skips, deadlines, stop."""

import sys
import threading

import pytest
from region_tracking.drivers.keepalive import KeepAliveThread, SWITCH_INTERVAL


def _wait_for(condition, timeout=10.0):
    event = threading.Event()
    for _ in range(int(timeout / 0.01)):
        if condition():
            return True
        event.wait(0.01)
    return condition()


def test_ticks_until_stopped_and_shortens_the_switch_interval():
    before = sys.getswitchinterval()
    ticks = []
    clock = KeepAliveThread(0.01, lambda: ticks.append(1), name='test_keepalive')
    try:
        clock.start()
        assert clock.running
        assert _wait_for(lambda: len(ticks) >= 5)
        assert sys.getswitchinterval() <= SWITCH_INTERVAL
    finally:
        clock.stop()
        sys.setswitchinterval(before)
    assert not clock.running
    count = len(ticks)
    threading.Event().wait(0.05)
    assert len(ticks) == count == clock.ticks


def test_a_failing_tick_is_reported_and_the_clock_goes_on():
    errors, calls = [], []

    def tick():
        calls.append(1)
        if len(calls) == 2:
            raise RuntimeError('bad frame')

    clock = KeepAliveThread(0.01, tick, on_error=errors.append)
    try:
        clock.start()
        assert _wait_for(lambda: len(calls) >= 4)
    finally:
        clock.stop()
    assert len(errors) == 1 and 'bad frame' in str(errors[0])


def test_periods_slept_through_are_skipped_not_caught_up():
    """A clock that jumps a second ahead: one late tick, two periods skipped, then on time."""
    now = [0.25]
    ticks = []
    clock = None

    def tick():
        ticks.append(now[0])
        if len(ticks) == 1:
            now[0] += 1.0            # deadline 0.75 is ticked 0.5 late; 1.0 and 1.25 skipped
        elif len(ticks) == 2:
            now[0] += 0.25
        else:
            clock._stop.set()

    clock = KeepAliveThread(0.25, tick, clock=lambda: now[0])
    clock.start()
    assert _wait_for(lambda: not clock.running)
    assert clock.skipped == 2
    assert ticks == [0.25, 1.25, 1.5]


def test_the_tick_knows_its_deadline_and_the_next():
    """The deadline and the next one as the tick sees them; after skipped periods, the last."""
    now = [10.0]
    seen = []
    clock = None

    def tick():
        seen.append((now[0], clock.deadline, clock.next_deadline))
        if len(seen) == 2:
            now[0] += 0.9            # the next wakes at 11.05: 10.75 slept through, 11.0 due
        elif len(seen) == 4:
            clock._stop.set()
        now[0] += 0.1 if len(seen) < 2 else 0.05

    clock = KeepAliveThread(0.25, tick, clock=lambda: now[0])
    assert clock.deadline is None and clock.next_deadline is None
    clock.start()
    assert _wait_for(lambda: not clock.running)
    # start 10.0; the fake clock stands still while the thread waits, so every tick comes
    # at the fake time it was left at
    assert [(d, n) for _, d, n in seen] == [(10.25, 10.5), (10.5, 10.75), (11.0, 11.25),
                                            (11.25, 11.5)]
    assert clock.skipped == 1
    # the next deadline a tick is told is, float for float, the deadline of the next tick
    # (unless the thread sleeps through it)
    assert seen[0][2] == seen[1][1] and seen[2][2] == seen[3][1]


def test_deadlines_on_the_real_clock():
    """Each tick serves a deadline at or before it; the next is one period later."""
    seen = []
    clock = None

    def tick():
        seen.append((clock.clock(), clock.deadline, clock.next_deadline))

    clock = KeepAliveThread(0.01, tick)
    try:
        clock.start()
        assert _wait_for(lambda: len(seen) >= 5)
    finally:
        clock.stop()
    for at, deadline, following in seen:
        assert at >= deadline - 1e-3               # Event.wait does not return early
        assert following == pytest.approx(deadline + 0.01)


def test_period_must_be_positive():
    with pytest.raises(ValueError):
        KeepAliveThread(0.0, lambda: None)
