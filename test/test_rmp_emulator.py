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

"""The RMP emulator model, and the transports + link against it over a pty and python-can."""

import os
import time
import uuid

import pytest
from region_tracking.core import rmp_protocol as rp
from region_tracking.drivers.can_transport import CanTransport
from region_tracking.drivers.link import RmpLink
from region_tracking.drivers.serial_transport import SerialTransport
from region_tracking.drivers.transport import Backoff, TransportError
from region_tracking.sim.rmp_base_model import RmpEmulator
from region_tracking.tools.rmp_emulator import CanEmulator, PtyEmulator

RMP200 = rp.rmp_type('rmp200')
ZERO = rp.command_message(0.0, 0.0, RMP200)


def wait_until(predicate, timeout=30.0, period=0.02):
    """Poll predicate until true or timeout; return its last value."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(period)
    return predicate()


# --- the model -------------------------------------------------------------------------------
def test_watchdog_stops_the_base():
    emu = RmpEmulator(RMP200, watchdog=0.4)
    for i in range(1, 101):                                # 1 s of commands at 100 Hz
        emu.handle(rp.command_message(0.5, 0.0, RMP200), i * 0.01)
        emu.step(i * 0.01)
    assert emu.velocity == pytest.approx(166 / 332)
    t = 1.0
    while t < 1.39:
        t += 0.01
        emu.step(t)
    assert emu.commanded == (pytest.approx(166 / 332), 0.0) and emu.events.watchdog_trips == 0
    while t < 2.0:
        t += 0.01
        emu.step(t)
    assert emu.events.watchdog_trips == 1 and emu.watchdog_tripped
    assert emu.commanded == (0.0, 0.0) and emu.velocity == 0.0


def test_configuration_and_shutdown():
    lines = []
    emu = RmpEmulator(RMP200, log=lines.append)
    emu.handle(rp.command_message(3.0, 0.0, RMP200, *rp.config_max_velocity_scale(0.5)), 0.0)
    for i in range(1, 301):
        emu.handle(rp.command_message(3.0, 0.0, RMP200), i * 0.01)
        emu.step(i * 0.01)
    assert emu.velocity == pytest.approx(RMP200.max_velocity * 0.5)
    assert 'config: max velocity scale 8/16' in lines
    emu.handle(rp.command_message(0.0, 0.0, RMP200, *rp.config_gain_schedule('heavy')), 3.0)
    emu.handle(rp.command_message(0.0, 0.0, RMP200, *rp.config_reset_integrators()), 3.0)
    status = emu.status()
    assert status.gain_schedule == 2
    assert (status.left_wheel_counts, status.right_wheel_counts, status.yaw_counts) == (0, 0, 0)
    emu.handle(rp.command_message(0.0, 0.0, RMP200, *rp.config_balance_lockout(True)), 3.0)
    emu.handle(rp.command_message(0.0, 0.0, RMP200, *rp.config_operational_mode('balance')),
               3.0)
    assert emu.mode == 1 and 'config: balance mode refused (locked out)' in lines
    emu.handle(rp.command_message(0.0, 0.0, RMP200, *rp.config_operational_mode('disabled')),
               3.0)
    assert not emu.status().motors_enabled
    emu.handle(rp.shutdown_message(), 3.1)
    assert not emu.powered and emu.events.shutdowns == 1


# --- serial over a pty ---------------------------------------------------------------------------
def _link(transport, statuses, **kwargs):
    return RmpLink(transport, rp.StatusDecoder(RMP200), statuses.append, ZERO,
                   backoff=Backoff(0.1, 0.5), **kwargs)


def test_serial_link_over_pty_with_garbage():
    emu = PtyEmulator(RmpEmulator(RMP200), garbage_every=5).start()
    statuses = []
    link = _link(SerialTransport(emu.path), statuses)
    try:
        assert os.path.realpath(emu.path).startswith('/dev/')
        link.start()
        assert wait_until(lambda: link.streaming), link.stats()

        def moving():
            link.send(rp.command_message(0.5, 0.0, RMP200))
            return statuses and statuses[-1].left_wheel_speed > 0.49
        assert wait_until(moving, period=0.05), statuses[-1:]
        s = statuses[-1]
        assert s.commanded_velocity == pytest.approx(0.5, abs=0.003)
        assert s.motors_enabled and s.mode_name == 'tractor'
        stats = link.stats()
        assert stats['bad_checksum'] > 0 and stats['garbage_bytes'] > 0
        assert stats['status_cycles'] > 10 and link.losses == 0
    finally:
        link.stop()
        emu.stop()


def test_serial_port_closes_and_comes_back(tmp_path):
    path = str(tmp_path / 'ttyRMP')
    emu = PtyEmulator(RmpEmulator(RMP200), link=path).start()
    statuses = []
    events = []
    link = _link(SerialTransport(path), statuses, status_timeout=1.0,
                 log=lambda level, text, throttled: events.append((level, text)))
    try:
        link.start()
        assert wait_until(lambda: link.streaming), link.stats()
        emu.stop()                                  # the device goes away
        assert wait_until(lambda: link.losses >= 1 and not link.is_open), link.stats()
        assert not os.path.exists(path)
        assert wait_until(lambda: any('lost' in text for level, text in events
                                      if level == 'error')), events
        assert wait_until(lambda: link.open_failures >= 1)
        before = link.decoder.cycles
        emu = PtyEmulator(RmpEmulator(RMP200), link=path).start()     # and comes back
        assert wait_until(lambda: link.streaming and link.decoder.cycles > before + 10,
                          timeout=60), link.stats()
        assert link.connects >= 2
    finally:
        link.stop()
        emu.stop()


def test_serial_unavailable_port_raises_transport_error():
    transport = SerialTransport('/dev/does-not-exist-rmp')
    with pytest.raises(TransportError, match='unavailable'):
        transport.connect()
    with pytest.raises(TransportError):
        transport.send(ZERO)


# --- CAN with python-can -------------------------------------------------------------------------
def test_can_link_on_virtual_bus():
    channel = f'rmp_test_{uuid.uuid4().hex[:8]}'
    emu = CanEmulator(RmpEmulator(RMP200), 'virtual', channel, garbage_every=3).start()
    statuses = []
    link = _link(CanTransport('virtual', channel), statuses)
    try:
        link.start()
        assert wait_until(lambda: link.streaming), link.stats()

        def turning():
            link.send(rp.command_message(0.0, 0.5, RMP200))
            return statuses and statuses[-1].yaw_rate > 0.49
        assert wait_until(turning, period=0.05)
        s = statuses[-1]
        assert s.left_wheel_speed < 0 < s.right_wheel_speed      # CCW turn in place
        stats = link.stats()
        assert stats['bad_frames'] > 0 and stats['frames'] > 0 and link.losses == 0
    finally:
        link.stop()
        emu.stop()


def test_can_silent_bus_is_a_lost_link():
    channel = f'rmp_test_{uuid.uuid4().hex[:8]}'
    events = []
    link = _link(CanTransport('virtual', channel), [], status_timeout=0.3,
                 log=lambda level, text, throttled: events.append((level, text)))
    try:
        link.start()
        assert wait_until(lambda: link.losses >= 1)
        assert wait_until(lambda: any('no valid RMP status' in text for _, text in events))
        assert link.connects >= 1
    finally:
        link.stop()


# --- the console script ------------------------------------------------------------------
def test_console_script_serves_a_pty(ros_env, tmp_path):
    path = str(tmp_path / 'ttyRMP')
    proc = ros_env.start_module('region_tracking.tools.rmp_emulator', '--link', path,
                                '--report', '0.5')
    proc.wait_for('ready on serial /dev/', timeout=60)
    statuses = []
    link = _link(SerialTransport(path), statuses)
    try:
        link.start()
        assert wait_until(lambda: len(statuses) > 20, timeout=60), link.stats()
        assert wait_until(lambda: link.send(rp.command_message(0.2, 0.0, RMP200))
                          and statuses[-1].left_wheel_speed > 0.19, period=0.05)
        proc.wait_for('command stream started', timeout=60)
        proc.wait_for('watchdog: no command for 0.40 s', timeout=60)     # we stopped sending
        proc.wait_for(r'state v=0\.000 .*commands=[1-9].*watchdog_trips=1', timeout=60)
    finally:
        link.stop()
    assert proc.stop() == 0
    assert not os.path.exists(path)
    assert 'Traceback' not in proc.output
