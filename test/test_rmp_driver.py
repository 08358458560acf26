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
rmp_driver end to end over real DDS against the RMP emulator, on a pty and on CAN.

Every process is separate: the emulator console script (a pty the driver opens by a real tty
path, or a python-can udp_multicast bus), the driver node, and the topic tool / probe.
Waits are on messages and log lines with generous timeouts; nothing asserts on timing.
The keep-alive's prepared frames are checked in process, on a hand-driven clock.
"""

import math
import os
import re
import threading
import time
import uuid

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from region_tracking.core import rmp_protocol as rp
from region_tracking.core.rmp_kinematics import CommandShaper
from region_tracking.nodes.rmp_driver_node import RmpDriverNode
from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS
from region_tracking.sim.rmp_base_model import RmpEmulator
from region_tracking.tools.rmp_emulator import CanEmulator
from std_srvs.srv import Trigger

pytestmark = pytest.mark.ros

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'config', 'rmp_driver.yaml')
PROBE = os.path.join(ROOT, 'test', 'processes', 'probe_rmp.py')
TOOL = 'region_tracking.tools.topic'
EMULATOR = 'region_tracking.tools.rmp_emulator'
DRIVER = 'region_tracking.nodes.rmp_driver_node'
NS = '/robot1'


def json_lines(proc):
    """Parse the JSON lines a topic echo printed so far."""
    return proc.messages()


def m_x(odom: dict) -> float:
    """Return the x position of an echoed nav_msgs/Odometry."""
    return odom['pose']['pose']['position']['x']


def wait_message(proc, predicate, timeout=60.0, after=0):
    """Wait for an echoed message (index >= after) satisfying predicate; return it."""
    return proc.first_message(predicate, timeout, start=after)[1]


def echo(ros_env, topic, type_name, *extra):
    """Start an echo of NS/topic."""
    return ros_env.start_module(TOOL, 'echo', topic if topic.startswith('/') else
                                f'{NS}/{topic}', type_name, *extra, name=f'echo {topic}')


def start_driver(ros_env, *params):
    """Start rmp_driver in NS with the shipped config plus -p overrides."""
    args = ['--ros-args', '-r', f'__ns:={NS}', '--params-file', CONFIG]
    for p in params:
        args += ['-p', p]
    return ros_env.start_module(DRIVER, *args, name='rmp_driver')


def diag_values(msg):
    """Return the key/value pairs of the rmp_driver status in a DiagnosticArray dict."""
    for status in msg['status']:
        if status['name'].startswith('rmp_driver'):
            return {kv['key']: kv['value'] for kv in status['values']}, status
    return None, None


def state_lines(proc):
    """Return the emulator's state lines parsed into dicts."""
    out = []
    for line in list(proc.lines):
        if ' state ' in line:
            out.append(dict(re.findall(r'(\w+)=(\S+)', line)))
    return out


def probe(ros_env, *args):
    """Run test/processes/probe_rmp.py; return its RESULT dict."""
    return ros_env.run_probe([PROBE] + list(args), timeout=90)[1]


def test_serial_motion_timeout_garbage_and_bad_input(ros_env, tmp_path):
    tty = str(tmp_path / 'ttyRMP')
    # Integrators start 3647 counts below the int32 wrap: odom runs through it at 0.5 m/s.
    emu = ros_env.start_module(EMULATOR, '--link', tty, '--report', '0.25',
                               '--garbage-every', '7', '--initial-counts', '2147480000',
                               name='emulator')
    emu.wait_for('ready on serial /dev/', timeout=60)
    driver = start_driver(ros_env, f'port:={tty}')
    driver.wait_for('RMP status streaming', timeout=60)
    emu.wait_for(r'config: max velocity scale 16/16', timeout=60)   # applied at start
    emu.wait_for(r'config: gain schedule light', timeout=60)

    odom = echo(ros_env, 'odom', 'nav_msgs/msg/Odometry')
    cmd = ros_env.start_module(TOOL, 'pub', f'{NS}/cmd_vel', 'geometry_msgs/msg/Twist',
                               '{"linear": {"x": 0.5}}', '--rate', '10', name='cmd_vel')
    moving = wait_message(odom, lambda m: m['twist']['twist']['linear']['x'] > 0.49)
    assert moving['header']['frame_id'] == 'robot1/odom'
    assert moving['child_frame_id'] == 'robot1/base_link'  # the namespace as frame prefix
    later = wait_message(odom, lambda m: m['pose']['pose']['position']['x']
                         > moving['pose']['pose']['position']['x'] + 0.2)
    assert abs(later['pose']['pose']['position']['y']) < 0.01
    xs = [m['pose']['pose']['position']['x'] for m in json_lines(odom)]
    assert all(b >= a - 1e-9 for a, b in zip(xs, xs[1:]))  # monotonic through the wrap
    assert xs[-1] < 5.0
    # the RMP was commanded 166 counts = 0.5 m/s
    assert any(abs(float(s.get('cmd_v', 0)) - 0.5) < 0.002 for s in state_lines(emu))

    cmd.stop()                                             # cmd_vel stops
    seen = len(json_lines(odom))
    wait_message(odom, lambda m: abs(m['twist']['twist']['linear']['x']) < 1e-6, after=seen)
    # The zero came from the driver's motor_timeout (commands keep flowing, cmd_v=0), not
    # from the RMP's own watchdog.
    n_state = len(state_lines(emu))
    emu.wait_for(r'state v=0\.000 .*cmd_v=0\.000', timeout=30)
    deadline = time.monotonic() + 30
    while len(state_lines(emu)) < n_state + 3 and time.monotonic() < deadline:
        time.sleep(0.1)
    last = state_lines(emu)[-1]
    assert last['watchdog_trips'] == '0' and last['watchdog'] == '0', last
    assert int(last['commands']) > 0

    # Bad input: NaN cmd_vel is dropped with a warning, nothing moves.
    nan = ros_env.start_module(TOOL, 'pub', f'{NS}/cmd_vel', 'geometry_msgs/msg/Twist',
                               '{"linear": {"x": NaN}, "angular": {"z": 0.3}}', '--rate', '10',
                               name='nan')
    driver.wait_for('cmd_vel dropped: non-finite', timeout=60)
    n_state = len(state_lines(emu))
    deadline = time.monotonic() + 30
    while len(state_lines(emu)) < n_state + 4 and time.monotonic() < deadline:
        time.sleep(0.1)
    assert all(s['cmd_v'] == '0.000' and s['cmd_w'] == '0.000'
               for s in state_lines(emu)[n_state:]), state_lines(emu)[n_state:]
    nan.stop()

    # Garbage on the line was survived and counted; diagnostics, battery and rmp/imu flow.
    diag = echo(ros_env, '/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', '--reliable')
    msg = wait_message(diag, lambda m: diag_values(m)[0] is not None
                       and int(diag_values(m)[0]['bad_checksum']) > 0)
    values, status = diag_values(msg)
    assert status['level'] == [0], status                  # OK (a byte field echoes as [n])
    assert int(values['garbage_bytes']) > 0
    driver.wait_for(r'line errors on serial .* bad frames', timeout=30)
    assert float(values['powerbase_battery_voltage']) == 72.0
    assert values['operational_mode'] == 'tractor' and values['motors_enabled'] == 'True'
    assert values['losses'] == '0'
    assert values['odometry_rebaselines'] == '0'           # the wrap was not a jump
    # the keep-alive thread's own account (drivers/keepalive.py)
    assert int(values['keepalive_ticks']) > 0 and float(values['keepalive_max_late_ms']) >= 0.0
    assert int(values['keepalive_skipped']) >= 0
    assert float(values['keepalive_max_write_late_ms']) >= 0.0
    assert int(values['keepalive_prepared_frames']) + int(values['keepalive_computed_frames']) > 0
    assert values['keepalive_scheduling'] in ('SCHED_FIFO 10', 'nice -10', 'default')
    battery = echo(ros_env, 'battery', 'sensor_msgs/msg/BatteryState', '--count', '1')
    bat = wait_message(battery, lambda m: True)
    assert bat['voltage'] == 72.0 and abs(bat['percentage'] - 0.6) < 1e-6
    # sensor_msgs/BatteryState: NaN for what is not measured (the RMP reports only a voltage)
    unmeasured = ('current', 'charge', 'capacity', 'temperature', 'design_capacity')
    assert all(math.isnan(bat[k]) for k in unmeasured)
    imu = echo(ros_env, 'rmp/imu', 'sensor_msgs/msg/Imu', '--count', '1')
    m = wait_message(imu, lambda m: True)
    assert m['header']['frame_id'] == 'robot1/base_link'
    assert abs(m['orientation']['w'] - 1.0) < 1e-6
    assert m['linear_acceleration_covariance'][0] == -1.0
    assert driver.alive() and 'Traceback' not in driver.output
    assert driver.stop() == 0


def test_services_parameters_and_reconnect(ros_env, tmp_path):
    tty = str(tmp_path / 'ttyRMP')
    emu = ros_env.start_module(EMULATOR, '--link', tty, '--report', '0.25', name='emulator')
    emu.wait_for('ready on serial /dev/', timeout=60)
    driver = start_driver(ros_env, f'port:={tty}', 'max_linear_velocity:=2.0')
    driver.wait_for('RMP status streaming', timeout=60)
    odom = echo(ros_env, 'odom', 'nav_msgs/msg/Odometry')
    ros_env.start_module(TOOL, 'pub', f'{NS}/cmd_vel', 'geometry_msgs/msg/Twist',
                         '{"linear": {"x": 0.8}}', '--rate', '10', name='cmd_vel')
    wait_message(odom, lambda m: m['twist']['twist']['linear']['x'] > 0.79)

    # Run-time configuration: velocity_scale 0.5 -> config command 10 with 8/16.
    res = probe(ros_env, 'param', f'{NS}/rmp_driver', 'velocity_scale', '0.5')
    assert res['success'], res
    emu.wait_for(r'config: max velocity scale 8/16', timeout=60)
    res = probe(ros_env, 'param', f'{NS}/rmp_driver', 'velocity_scale', '1.5')
    assert not res['success'] and 'velocity_scale' in res['message']

    # ~/stop: zero although cmd_vel keeps coming; ~/enable brings motion back.
    res = probe(ros_env, 'trigger', f'{NS}/rmp_driver/stop')
    assert res['success'], res
    seen = len(json_lines(odom))
    wait_message(odom, lambda m: abs(m['twist']['twist']['linear']['x']) < 1e-6, after=seen)
    driver.wait_for('cmd_vel dropped: the base is disabled', timeout=60)
    res = probe(ros_env, 'setbool', f'{NS}/rmp_driver/enable', 'true')
    assert res['success'], res
    seen = len(json_lines(odom))
    wait_message(odom, lambda m: m['twist']['twist']['linear']['x'] > 0.79, after=seen)

    # ~/reset_integrators: the RMP gets config 50 (0x0F) and odometry restarts near zero.
    # (Counted before the call: the driver restarts its pose at once, and under load the
    # emulator's log line can come after the pose has driven past 0.5 m again.)
    wait_message(odom, lambda m: m_x(m) > 1.0)          # it has driven away from zero
    seen = len(json_lines(odom))
    res = probe(ros_env, 'trigger', f'{NS}/rmp_driver/reset_integrators')
    assert res['success'], res
    emu.wait_for(r'config: reset integrators 0x0f', timeout=60)
    wait_message(odom, lambda m: m_x(m) < 0.5, after=seen)

    # The port closes (emulator gone) and comes back on the same path: recovered.
    assert emu.stop() == 0
    driver.wait_for('RMP link lost', timeout=60)
    driver.wait_for('RMP not reachable', timeout=60)
    emu2 = ros_env.start_module(EMULATOR, '--link', tty, '--report', '0.25', name='emulator2')
    emu2.wait_for('ready on serial /dev/', timeout=60)
    emu2.wait_for('command stream started', timeout=60)
    emu2.wait_for(r'config: max velocity scale 8/16', timeout=60)   # re-applied on reconnect
    deadline = time.monotonic() + 60
    while driver.output.count('RMP status streaming') < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    assert driver.output.count('RMP status streaming') >= 2, driver.output[-3000:]
    seen = len(json_lines(odom))
    wait_message(odom, lambda m: m['twist']['twist']['linear']['x'] > 0.79, after=seen)
    assert driver.alive() and 'Traceback' not in driver.output
    assert driver.stop() == 0


def test_can_udp_multicast_motion_with_stalled_sim_clock(ros_env):
    port = str(30000 + (ros_env.domain_id * 97 + os.getpid()) % 20000)
    emu = ros_env.start_module(EMULATOR, '--interface', 'can', '--can-interface',
                               'udp_multicast', '--can-port', port, '--report', '0.25',
                               '--garbage-every', '5', name='emulator')
    emu.wait_for('ready on CAN udp_multicast', timeout=60)
    driver = start_driver(ros_env, 'interface:=can', 'can_interface:=udp_multicast',
                          'can_channel:=239.74.163.2', f'can_port:={port}',
                          'use_sim_time:=true')   # no /clock: keepalive and timeout still run
    driver.wait_for('RMP status streaming on CAN udp_multicast', timeout=60)
    odom = echo(ros_env, 'odom', 'nav_msgs/msg/Odometry')
    cmd = ros_env.start_module(TOOL, 'pub', f'{NS}/cmd_vel', 'geometry_msgs/msg/Twist',
                               '{"linear": {"x": 0.5}, "angular": {"z": 0.3}}', '--rate', '10',
                               name='cmd_vel')
    m = wait_message(odom, lambda m: m['twist']['twist']['linear']['x'] > 0.49
                     and m['twist']['twist']['angular']['z'] > 0.29)
    assert m['header']['frame_id'] == 'robot1/odom'
    wait_message(odom, lambda m: m['pose']['pose']['position']['y'] > 0.05)   # CCW: left
    cmd.stop()
    seen = len(json_lines(odom))
    wait_message(odom, lambda m: abs(m['twist']['twist']['linear']['x']) < 1e-6, after=seen)
    assert driver.alive() and 'Traceback' not in driver.output
    assert driver.stop() == 0


def test_in_process_node_on_virtual_can(ros_env, monkeypatch):
    """RmpDriverNode(**kwargs) built in this process, on a python-can virtual bus."""
    for key in ('ROS_HOME', 'ROS_LOG_DIR', 'ROS_AUTOMATIC_DISCOVERY_RANGE'):
        monkeypatch.setenv(key, ros_env.env[key])
    channel = f'rmp_node_{uuid.uuid4().hex[:8]}'
    emu = CanEmulator(RmpEmulator(rp.rmp_type('rmp100')), 'virtual', channel).start()
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ros_env.domain_id)
    executor = SingleThreadedExecutor(context=context)
    node = probe_node = None
    try:
        node = RmpDriverNode(context=context, parameter_overrides=[
            Parameter('interface', value='can'), Parameter('can_interface', value='virtual'),
            Parameter('can_channel', value=channel), Parameter('rmp_type', value='rmp100'),
            Parameter('max_linear_acceleration', value=0.5)])
        assert node.get_name() == 'rmp_driver'
        probe_node = rclpy.create_node('rmp_test_probe', context=context)
        odoms = []
        probe_node.create_subscription(Odometry, 'odom', odoms.append, SENSOR_QOS)
        cmd = probe_node.create_publisher(Twist, 'cmd_vel', RELIABLE_QOS)
        executor.add_node(node)
        executor.add_node(probe_node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        twist = Twist()
        twist.linear.x = 0.6
        deadline = time.monotonic() + 60
        peak = 0.0
        target = 241 / 401                                   # 0.6 m/s on an RMP 100
        while time.monotonic() < deadline and emu.emu.velocity < target - 1e-9:
            cmd.publish(twist)
            peak = max(peak, emu.emu.commanded[0])
            time.sleep(0.05)
        assert emu.emu.velocity == pytest.approx(target)
        assert peak <= target + 1e-9                         # never beyond the request
        assert emu.emu.events.config_commands >= 6
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (
                odoms and odoms[-1].twist.twist.linear.x > 0.59):
            cmd.publish(twist)
            time.sleep(0.05)
        assert odoms and odoms[-1].twist.twist.linear.x > 0.59
        assert odoms[-1].pose.pose.position.x > 0.0
        # the keep-alive sent frames prepared ahead (after a write or a cmd_vel; the
        # configuration commands went in them too)
        assert node._prepared_sent > 0
    finally:
        executor.shutdown()
        for n in (node, probe_node):
            if n is not None:
                n.destroy_node()
        rclpy.try_shutdown(context=context)
        emu.stop()


def test_no_hardware_retries_and_exits_cleanly(ros_env, tmp_path):
    missing = str(tmp_path / 'no-such-tty')
    driver = start_driver(ros_env, f'port:={missing}', 'reconnect_initial:=0.2',
                          'reconnect_max:=0.4')
    driver.wait_for(rf'ERROR.*RMP not reachable: serial {re.escape(missing)} .*unavailable',
                    timeout=60)
    driver.wait_for(r'WARN.*RMP not reachable.*retrying in 0\.4 s', timeout=60)
    diag = echo(ros_env, '/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', '--reliable')
    msg = wait_message(diag, lambda m: diag_values(m)[0] is not None)
    values, status = diag_values(msg)
    assert status['level'] == [2] and 'unavailable' in status['message'], status
    assert values['open'] == 'False' and int(values['open_failures']) >= 1
    assert driver.alive()
    assert driver.stop() == 0 and 'Traceback' not in driver.output


class _FakeLink:
    """An RmpLink stand-in: records what is sent, and checks the locks held meanwhile."""

    def __init__(self, node):
        self.node = node
        self.streaming = True
        self.is_open = True
        self.losses = 0
        self.sent = []
        self.transport = type('T', (), {'description': 'fake'})()

    def send(self, msg):
        # the write happens outside the command lock, inside the frame-order lock
        assert not self.node._command_lock.locked()
        assert self.node._send_lock.locked()
        self.sent.append(msg)
        return True

    def stats(self):
        return {'streaming': self.streaming, 'last_error': ''}

    def stop(self, send_zero=True):
        pass


class _FakeKeepAlive:
    """The keep-alive's deadlines, set by the test; tick() runs the node's tick at one."""

    def __init__(self, node, clock, period=0.05):
        self.node, self.clock, self.period = node, clock, period
        self.deadline = None
        self.next_deadline = 1.0
        self.ticks = self.skipped = 0
        self.max_late = 0.0
        self.scheduling = 'fake'

    def tick(self, late=0.0, skip=0):
        self.deadline = self.next_deadline + skip * self.period
        self.next_deadline = self.deadline + self.period
        self.clock[0] = self.deadline + late
        self.ticks += 1
        self.node._on_keepalive()
        return self.node.link.sent[-1] if self.node.link.sent else None

    def stop(self):
        pass


def _frame(shaped, config=(rp.CFG_NONE, 0), rmp=rp.rmp_type('rmp200')):
    return rp.command_message(shaped.linear, shaped.angular, rmp, *config)


def test_keepalive_prepared_frames_on_a_fake_link(ros_env, monkeypatch, tmp_path):
    """
    The keep-alive sends the frame prepared ahead when nothing changed since, else computes it.

    The prepared frame is what the shaper gives at the deadline; every change (cmd_vel,
    ~/stop, parameters, a config command, the link, another deadline, motor_timeout passed at
    the real time of the tick) gives the frame computed at the tick.
    """
    for key in ('ROS_HOME', 'ROS_LOG_DIR', 'ROS_AUTOMATIC_DISCOVERY_RANGE'):
        monkeypatch.setenv(key, ros_env.env[key])
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ros_env.domain_id)
    node = None
    try:
        node = RmpDriverNode(context=context, parameter_overrides=[
            Parameter('port', value=str(tmp_path / 'no-such-tty')),
            Parameter('reconnect_initial', value=60.0), Parameter('reconnect_max', value=60.0)])
        node.keepalive.stop()
        node.link.stop(send_zero=False)
        clock = [0.0]
        node._now = lambda: clock[0]
        node.link = link = _FakeLink(node)
        node.keepalive = ka = _FakeKeepAlive(node, clock)
        # the reference: the shaper as the keep-alive drives it, stepped at the same times
        ref = CommandShaper(1.0, 1.0, 1.0, 2.0, 0.5)

        def counts():
            return node._prepared_sent, node._computed_sent

        def twist(x):
            msg = Twist()
            msg.linear.x = x
            return msg

        assert ka.tick() == _frame(ref.step(1.0)) and counts() == (0, 1)   # nothing prepared
        assert ka.tick(late=0.004) == _frame(ref.step(1.05)) and counts() == (1, 1)

        clock[0] = 1.06                                      # a cmd_vel between two ticks
        node._on_cmd_vel(twist(0.5))
        ref.request(0.5, 0.0, 1.06)
        assert node._prepared.deadline == 1.1                # prepared again, by the callback
        for i in range(3):                                   # sent as prepared, at deadlines
            sent = ka.tick(late=0.003)
            expected = ref.step(ka.deadline)
            assert sent == _frame(expected) and expected.linear > 0.0
        assert counts() == (4, 1)
        assert node.shaper.output == ref.output

        # a tick after a skipped deadline: the frame prepared for the skipped one is not sent
        sent = ka.tick(skip=1, late=0.001)
        assert sent == _frame(ref.step(ka.deadline + 0.001)) and counts() == (4, 2)

        # motor_timeout: the last request was at 1.06; the deadline 1.55 is within 0.5 s of
        # it, but the tick comes at 1.57: zero, as the step at the tick gives
        while ka.next_deadline < 1.55 - 1e-6:
            ka.tick()
            ref.step(ka.deadline)
        assert ka.next_deadline == pytest.approx(1.55)
        assert not node._prepared.preview.command.timed_out
        sent = ka.tick(late=0.02)
        expected = ref.step(ka.deadline + 0.02)
        assert expected.timed_out and sent == _frame(expected)
        assert sent == rp.command_message(0.0, 0.0, node.rmp)
        prepared, computed = counts()
        assert computed == 3

        # ~/stop: zero written at once, the prepared motion frame is never sent
        clock[0] = ka.next_deadline - 0.01
        node._on_cmd_vel(twist(0.8))
        ref.request(0.8, 0.0, clock[0])
        assert node._prepared is not None and node._prepared.preview.command.linear > 0.0
        node._on_stop(Trigger.Request(), Trigger.Response())
        ref.set_enabled(False)
        assert link.sent[-1] == rp.command_message(0.0, 0.0, node.rmp)
        assert node._prepared is None
        assert ka.tick() == _frame(ref.step(ka.deadline)) == link.sent[-2]
        assert counts() == (prepared, computed + 1)
        assert ka.tick() == _frame(ref.step(ka.deadline))    # prepared zero
        assert counts() == (prepared + 1, computed + 1)
        node.shaper.set_enabled(True)
        ref.set_enabled(True)

        # a parameter change invalidates; the next frame uses the new limits
        clock[0] = ka.next_deadline - 0.01
        node._on_cmd_vel(twist(0.8))
        ref.request(0.8, 0.0, clock[0])
        for _ in range(2):
            ka.tick()
            ref.step(ka.deadline)
        prepared, computed = counts()
        node.set_parameters([Parameter('max_linear_acceleration', value=4.0)])
        ref.configure(1.0, 1.0, 4.0, 2.0, 0.5)
        assert ka.tick() == _frame(ref.step(ka.deadline))
        assert counts() == (prepared, computed + 1)

        # a configuration command queued between two ticks goes out at the next one, once
        node._on_reset_integrators(Trigger.Request(), Trigger.Response())
        reset = rp.config_reset_integrators(rp.RESET_ALL)
        assert ka.tick() == _frame(ref.step(ka.deadline), reset)
        assert counts() == (prepared, computed + 2)
        assert ka.tick() == _frame(ref.step(ka.deadline)) and counts() == (prepared + 1,
                                                                           computed + 2)
        assert not node._config_queue
        # a queued command already in the prepared frame: sent by it, popped once
        node._on_params({'gain_schedule': 'tall'})           # queues config 13 ...
        ka.tick()
        ref.step(ka.deadline)                                # ... sent computed
        with node._command_lock:
            node._extend_config_locked([reset, reset])
        prepared, computed = counts()
        assert ka.tick() == _frame(ref.step(ka.deadline), reset)         # computed: queued
        assert ka.tick() == _frame(ref.step(ka.deadline), reset)         # prepared with it
        assert counts() == (prepared + 1, computed + 1) and not node._config_queue

        # the link: lost and back between two ticks, or not streaming: zero, nothing prepared
        link.losses += 1
        prepared, computed = counts()
        assert ka.tick() == _frame(ref.step(ka.deadline)) and counts() == (prepared,
                                                                           computed + 1)
        link.streaming = False
        assert ka.tick() == rp.command_message(0.0, 0.0, node.rmp)
        assert node._prepared is None and node.shaper.output == (0.0, 0.0)
        link.is_open = False
        n = len(link.sent)
        ka.tick()
        assert len(link.sent) == n                           # nothing written when closed

        # /diagnostics reports the write's lateness and the two kinds of frames
        published = []
        monkeypatch.setattr(node, '_publish', lambda pub, msg: published.append(msg))
        node._on_diagnostics()
        values = {kv.key: kv.value for kv in published[0].status[0].values}
        assert float(values['keepalive_max_write_late_ms']) == pytest.approx(20.0, abs=0.05)
        assert int(values['keepalive_prepared_frames']) == node._prepared_sent > 0
        assert int(values['keepalive_computed_frames']) == node._computed_sent > 0
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown(context=context)
