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
The package through the real ROS 2 tools, as a user drives it (colcon build, then `ros2 ...`).

`ros2 run` of every executable with its params file and `-p` overrides (whole numbers for
float parameters included), `ros2 param get/set/describe`, a bad start-up value (exit 2 with
the reason), `ros2 launch` of both launch files with and without arguments and with wrong
ones (nothing starts, nothing is left running), `ros2 topic echo` with the default (reliable,
volatile) QoS on every published topic of a launched team, its TF tree on /tf and
/tf_static, a teammate joining it, and Ctrl-C to the process group (every node exits 0, no
traceback). The team is launched once and several checks run against it. The tests that
exercise DDS (marked both_rmws) run on Fast DDS and on Cyclone DDS. The `ros2` CLI is a full
ROS install's when there is one, else the ros2-cli kit beside the project (test/ros2_cli.py);
without either these tests are skipped with the reason (in CI: they fail).
"""

from __future__ import annotations

import ast
import math
import os
import re
import shlex
import shutil
import signal
import subprocess
import time

import launch_output
import pytest
from region_tracking.runtime.exit_deadline import EXIT_MARK
from ros_harness import RosEnv

pytestmark = pytest.mark.ros

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: Subscribe as a tool with the default profile does (reliable, volatile, keep last 10).
DEFAULT_QOS = ['--qos-profile', 'system_default', '--qos-reliability', 'reliable',
               '--qos-durability', 'volatile', '--qos-depth', '10']

# The ros2 lines of README.md, run as written by the tests below (test_readme_lines checks
# that README.md shows exactly these).
README_ROBOT_LAUNCH = (
    'ros2 launch region_tracking robot.launch.py namespace:=robot1 '
    'params_file:=$(ros2 pkg prefix region_tracking)/share/region_tracking/config/examples/'
    'two_robot_team/robot1.yaml')
README_ROBOT_RUN = ('ros2 run region_tracking robot --with-driver --ros-args -r __ns:=/robot1 '
                    '--params-file robot1.yaml')
README_PLANNER_RUN = ('ros2 run region_tracking planner --ros-args -r __ns:=/robot1 '
                      '-p strategy:=local_gradient')
README_TEAM_LAUNCH = 'ros2 launch region_tracking sim_team.launch.py robots:=2 targets:=3'
README_GOAL_ECHO = 'ros2 topic echo /robot1/goal_pose'
README_DESCRIBE = 'ros2 param describe /robot1/planner grid_resolution'
README_RECORD = ('ros2 run region_tracking record -o team_bag --ros-args '
                 '-p use_sim_time:=true')
README_LINES = [README_ROBOT_LAUNCH, README_ROBOT_RUN, README_PLANNER_RUN, README_TEAM_LAUNCH,
                README_GOAL_ECHO, README_DESCRIBE, README_RECORD]


def console_scripts() -> dict:
    """Return {exe: module} from setup.py."""
    tree = ast.parse(open(os.path.join(ROOT, 'setup.py'), encoding='utf-8').read())
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and getattr(node.targets[0], 'id', '') == \
                'console_scripts':
            return {e.split('=')[0].strip(): e.split('=')[1].split(':')[0].strip()
                    for e in ast.literal_eval(node.value)}
    raise AssertionError('setup.py has no console_scripts list')


def bash(line: str) -> list:
    """Return the argv that runs a README line as a shell would."""
    return ['bash', '-c', 'exec ' + line]


def assert_clean_exit(proc, code: int, what: str) -> None:
    """
    Check a stopped ros2 process: exit 0, no traceback, no node dying or ended by deadline.

    what is the command line; when it is a `ros2 launch`, launch's own KeyboardInterrupt in a
    weakref callback is not counted (test/launch_output.py says why), every node's traceback is.
    """
    out = proc.output
    hung = out.find(EXIT_MARK)
    assert hung < 0, (f'{what}: a node hung in its clean-up and was ended by its stop deadline '
                      f'(runtime/exit_deadline.py):\n{out[max(0, hung - 3000):hung + 300]}')
    faults = launch_output.faults(out, launched=launch_output.is_launch(what))
    assert not faults, f'{what}: traceback on Ctrl-C:\n{faults[0]}\n\n{out[-6000:]}'
    assert not re.search(r'process has died|exit code -?[1-9]', out), \
        f'{what}: a node did not exit cleanly:\n{out[-6000:]}'
    assert code == 0, f'{what}: exit code {code}:\n{out[-4000:]}'


def run_parallel(ros2, commands: list, timeout: float = 90.0, at_once: int = 8) -> list:
    """
    Run commands, at_once at a time; return their (code, output) pairs in order.

    A bound on the processes at once: Cyclone DDS on localhost discovery has room for about
    32 participants per domain (the team's 13 included), and the machine has 2 cores.
    """
    results: list = []
    for first in range(0, len(commands), at_once):
        procs = [subprocess.Popen(c, env=ros2.env, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True,
                                  cwd=ros2.home)
                 for c in commands[first:first + at_once]]
        for proc in procs:
            try:
                out, _ = proc.communicate(timeout=timeout)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.communicate()
                out = 'timed out'
            results.append((proc.returncode, out))
    return results


#: `ros2 param --no-daemon` waits this long for discovery (its --spin-time; 0.5 s by default,
#: which a graph of ten processes on a loaded machine often outlasts: "Node not found").
SPIN_TIME = '2.0'


def param_cli(ros2, *args: str) -> str:
    """
    Return `ros2 param ...` output (no daemon; again if the node was not discovered yet).

    Only "Node not found" is asked again (a loaded machine can be slower to discover than
    SPIN_TIME); a call that hangs fails the test.
    """
    deadline = time.monotonic() + 120.0
    while True:
        try:
            out = ros2.run(*param_command(*args), timeout=60).stdout.strip()
        except subprocess.TimeoutExpired as hung:
            raise AssertionError(f'`ros2 param {" ".join(args)}` hung for 60 s') from hung
        if out != 'Node not found' or time.monotonic() > deadline:
            return out
        time.sleep(1.0)


def param_command(verb: str, node: str, *args: str) -> list:
    """Return the argv of `ros2 param <verb> node ...` as param_cli runs it."""
    return ['ros2', 'param', verb, '--no-daemon', '--spin-time', SPIN_TIME, node, *args]


def param_round(ros2, calls: list) -> list:
    """
    Run `ros2 param` calls [(verb, node, *args)] side by side; return their outputs in order.

    A call that hung fails the test; one that did not find its node yet is asked again alone
    (param_cli).
    """
    outputs = []
    for call, (_, out) in zip(calls, run_parallel(ros2, [param_command(*c) for c in calls],
                                                  timeout=60)):
        assert out != 'timed out', f'`ros2 param {" ".join(call)}` hung for 60 s'
        out = out.strip()
        if out == 'Node not found':
            out = param_cli(ros2, *call)
        outputs.append(out)
    return outputs


def param_get(ros2, node: str, name: str) -> str:
    """Return `ros2 param get` output."""
    return param_cli(ros2, 'get', node, name)


# -- ros2 run: every executable, its params file, -p overrides ------------------------------

NODE_RUNS = {
    # exe: (namespace, node name, [-p overrides], {parameter: expected `ros2 param get` text})
    'localizer': ('/cli_loc', 'localizer', ['publish_rate:=10'],
                  {'publish_rate': r'value is: 10(\.0)?$'}),
    'tracker_adapter': ('/cli_ta', 'tracker_adapter', ['broadcast_rate:=4'],
                        {'broadcast_rate': r'value is: 4(\.0)?$'}),
    'planner': ('/cli_pl', 'planner', ['update_rate:=2', 'strategy:=local_gradient'],
                {'update_rate': r'value is: 2(\.0)?$', 'strategy': r'value is: local_gradient'}),
    'navigator': ('/cli_nav', 'navigator', ['max_speed:=1'], {'max_speed': r'value is: 1(\.0)?$'}),
    'sim_world': ('/cli_sim', 'sim_world', ['num_targets:=3', 'robot_names:=[cli1]',
                                            'robot_poses:=[5.0, 5.0, 0.0]'],
                  {'num_targets': r'value is: 3$'}),
    'robot': ('/cli_robot', 'planner', ['strategy:=cog_following'],
              {'strategy': r'value is: cog_following'}),
    # radio mode's link: its own graph is the CLI's domain, the team a domain of its own
    'team_link': ('/cli_tl', 'team_link', ['max_report_rate:=4'],
                  {'max_report_rate': r'value is: 4(\.0)?$'}),
}


@pytest.fixture(scope='module')
def emulator(ros2):
    """`ros2 run region_tracking rmp_emulator`: a Segway RMP on a pty; yield its tty path."""
    proc = ros2.start('ros2', 'run', 'region_tracking', 'rmp_emulator', name='rmp_emulator')
    tty = proc.wait_for(r'RMP emulator .*ready on serial (\S+)', timeout=60).group(1)
    yield tty
    ros2.interrupt(proc)


@pytest.mark.both_rmws
def test_ros2_run_every_node_with_params_file_and_overrides(ros2, emulator):
    scripts = console_scripts()
    nodes = [exe for exe, module in scripts.items() if module.startswith('region_tracking.nodes')]
    assert set(nodes) == set(NODE_RUNS) | {'rmp_driver'}, nodes
    runs = dict(NODE_RUNS)
    runs['rmp_driver'] = ('/cli_rmp', 'rmp_driver', [f'port:={emulator}', 'keepalive_rate:=25'],
                          {'port': 'value is: ' + emulator, 'keepalive_rate':
                           r'value is: 25(\.0)?$'})
    procs = {}
    team_domain = RosEnv()              # a domain claimed for team_link's team side
    for exe, (ns, _, overrides, _) in runs.items():
        args = ['ros2', 'run', 'region_tracking', exe, '--ros-args', '-r', f'__ns:={ns}']
        if exe == 'team_link':
            args = (['env', f'ROS_DOMAIN_ID={team_domain.domain_id}'] + args[:4]
                    + ['--local-domain', str(ros2.domain_id)] + args[4:])
        config = ros2.share('config', ('robot' if exe == 'robot' else exe) + '.yaml')
        if os.path.exists(config):
            args += ['--params-file', config]
        for item in overrides:
            args += ['-p', item]
        procs[exe] = ros2.start(*args, name=exe)
    try:
        ros2.wait_nodes([f'{ns}/{name}' for ns, name, _, _ in runs.values()], timeout=120)
        gets = [(exe, ns, name, param, pattern) for exe, (ns, name, _, expect) in runs.items()
                for param, pattern in expect.items()]
        results = param_round(ros2, [('get', f'{ns}/{name}', param)
                                     for _, ns, name, param, _ in gets])
        for (exe, ns, name, param, pattern), out in zip(gets, results):
            assert re.search(pattern, out, re.M), f'{exe} {param}: {out}'
        # the driver's topics reach a default-QoS subscriber (REP 2003), and its TF
        driver_topics = [('/cli_rmp/odom', 'nav_msgs/msg/Odometry'),
                         ('/cli_rmp/rmp/imu', 'sensor_msgs/msg/Imu'),
                         ('/cli_rmp/battery', 'sensor_msgs/msg/BatteryState'),
                         ('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray')]
        echoes = run_parallel(ros2, [['ros2', 'topic', 'echo', '--once', '--timeout', '40',
                                      '--no-arr', *DEFAULT_QOS, topic, kind]
                                     for topic, kind in driver_topics], timeout=120)
        for (topic, _), (_, out) in zip(driver_topics, echoes):
            assert '---' in out, f'{topic}: nothing with the default QoS: {out[-500:]}'
        transforms, out = _echo_transforms(ros2, '/tf', {('cli_rmp/odom', 'cli_rmp/base_link')},
                                           [])
        assert ('cli_rmp/odom', 'cli_rmp/base_link') in transforms, (transforms, out)
        for exe, proc in procs.items():
            assert proc.alive(), f'{exe} exited:\n{proc.output[-4000:]}'
        planner = f'{runs["planner"][0]}/planner'
        # ranges visible, refused for the range (not the type), whole numbers for floats; the
        # calls of a round touch different parameters, so they run side by side
        described, refused, rate_set, strategy_set = param_round(ros2, [
            ('describe', planner, 'grid_resolution'), ('set', planner, 'grid_resolution', '-1'),
            ('set', planner, 'update_rate', '3'), ('set', planner, 'strategy', 'region_plus')])
        assert re.search(r'Min value', described) and re.search(r'Max value', described), \
            described
        # refused by rclpy itself for the descriptor's range, in its words (not the type)
        assert 'Setting parameter failed' in refused and 'out of range' in refused, refused
        assert 'type' not in refused.lower(), refused
        assert 'successful' in rate_set, rate_set
        assert 'successful' in strategy_set, strategy_set
        rate, strategy = param_round(ros2, [('get', planner, 'update_rate'),
                                            ('get', planner, 'strategy')])
        assert re.search(r'value is: 3(\.0)?$', rate), rate
        assert 'value is: region_plus' in strategy, strategy
    finally:
        codes = ros2.interrupt_all(procs)
        team_domain.close()
    for exe, proc in procs.items():
        assert_clean_exit(proc, codes[exe], f'ros2 run region_tracking {exe}')


#: Run in launch's interpreter: sim_team.launch.py's handler of the sim world's exit.
SIM_WORLD_EXITED = """
import importlib.util, sys, types
from launch.actions import Shutdown
spec = importlib.util.spec_from_file_location('sim_team_launch', sys.argv[1])
module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)
running, stopping = (types.SimpleNamespace(is_shutdown=flag) for flag in (False, True))
failed, clean = (types.SimpleNamespace(returncode=code) for code in (1, 0))
for name, event, context in (('failed', failed, running), ('clean', clean, running),
                             ('stopping', clean, stopping), ('stopping-failed', failed, stopping)):
    actions = module.sim_world_exited(event, context)
    print(name, actions if actions is None else [type(a).__name__ for a in actions])
later = module._shutdown_unless_stopping
print('later', [type(a).__name__ for a in later(running)], later(stopping))
"""


def test_sim_world_exit_shuts_a_running_launch_down_and_a_stopping_one_not_again(ros2):
    """
    A failed world shuts the team down; a clean exit (a stop signal) only later, if no Ctrl-C.

    A second SIGINT to nodes already exiting made launch report one of them "process has died"
    with exit code 255 (launch's signal polls and reaps it; asyncio's watcher then finds it
    gone): three times in CI on 2026-12-24, once after a first fix that looked only at whether
    the launch was shutting down (it may see the world's exit before its own SIGINT).
    """
    result = ros2.run('python', '-c', SIM_WORLD_EXITED, ros2.share('launch', 'sim_team.launch.py'),
                      check=True)
    out = result.stdout
    assert "failed ['Shutdown']" in out and "clean ['TimerAction']" in out, out
    assert 'stopping None' in out and 'stopping-failed None' in out, out
    assert "later ['Shutdown'] None" in out, out


def test_ros2_run_bad_value_exits_2_with_the_reason(ros2):
    result = ros2.run('ros2', 'run', 'region_tracking', 'planner', '--ros-args', '-p',
                      'grid_resolution:=-1', timeout=90)
    assert result.returncode == 2, result.stdout
    assert 'grid_resolution' in result.stdout and 'Traceback' not in result.stdout, \
        result.stdout


def test_ros2_run_tools(ros2):
    tools = ('report', 'experiment', 'sim_team', 'rmp_emulator', 'record')
    results = run_parallel(ros2, [['ros2', 'run', 'region_tracking', exe, '--help']
                                  for exe in tools])
    for exe, (code, out) in zip(tools, results):
        assert code == 0 and 'usage' in out.lower(), (exe, out)


# -- ros2 launch: arguments checked before anything starts ----------------------------------

@pytest.mark.parametrize('launch, argument', [
    ('sim_team.launch.py', 'robots:=abc'),
    ('sim_team.launch.py', 'targets:=-3'),
    ('robot.launch.py', 'strategy:=teleport'),
])
def test_ros2_launch_wrong_argument_starts_nothing(ros2, launch, argument):
    result = ros2.run('ros2', 'launch', 'region_tracking', launch, argument, timeout=90)
    assert result.returncode != 0, result.stdout
    assert argument.split(':=')[0] in result.stdout, result.stdout
    assert 'process started' not in result.stdout, result.stdout
    assert 'Traceback' not in result.stdout, result.stdout


@pytest.mark.both_rmws
def test_ros2_launch_sim_team_without_arguments(ros2):
    """The defaults: 3 robots, 12 targets, /clock ticking (every robot plans on sim time)."""
    proc = ros2.start('ros2', 'launch', 'region_tracking', 'sim_team.launch.py',
                      name='sim_team default')
    try:
        proc.wait_for(r"sim_world: 3 robots \['robot1', 'robot2', 'robot3'\], 12 targets.*"
                      r'clock on', timeout=120)
        proc.wait_for(r'\[robot3\.planner\]: goal \(', timeout=120)
    finally:
        code = ros2.interrupt(proc)
    assert_clean_exit(proc, code, 'ros2 launch sim_team.launch.py')
    assert proc.output.count('process has finished cleanly') == 13, proc.output[-6000:]


@pytest.mark.both_rmws
def test_ros2_launch_robot_from_readme(ros2):
    """Run the README's robot.launch.py line (driver on CAN without a bus: it keeps retrying)."""
    proc = ros2.start(*bash(README_ROBOT_LAUNCH), name='robot.launch.py')
    try:
        nodes = [f'/robot1/{n}' for n in ('rmp_driver', 'localizer', 'tracker_adapter',
                                          'planner', 'navigator')]
        ros2.wait_nodes(nodes, timeout=120)
        strategy, interface = param_round(ros2, [('get', '/robot1/planner', 'strategy'),
                                                 ('get', '/robot1/rmp_driver', 'interface')])
        assert 'value is: global_max' in strategy, strategy
        assert 'value is: can' in interface, interface
    finally:
        code = ros2.interrupt(proc)
    assert_clean_exit(proc, code, 'ros2 launch robot.launch.py')
    assert proc.output.count('process has finished cleanly') == 5, proc.output[-6000:]


@pytest.mark.both_rmws
def test_ros2_run_from_readme(ros2):
    """Run the README's `ros2 run ... robot --with-driver` and `ros2 run ... planner` lines."""
    shutil.copy(ros2.share('config', 'examples', 'two_robot_team', 'robot1.yaml'),
                os.path.join(ros2.home, 'robot1.yaml'))
    robot = ros2.start(*bash(README_ROBOT_RUN), name='robot --with-driver')
    try:
        ros2.wait_nodes(['/robot1/rmp_driver', '/robot1/planner'], timeout=120)
    finally:
        code = ros2.interrupt(robot)
    assert_clean_exit(robot, code, README_ROBOT_RUN)
    planner = ros2.start(*bash(README_PLANNER_RUN), name='planner')
    try:
        ros2.wait_nodes(['/robot1/planner'], timeout=120)
        assert 'value is: local_gradient' in param_get(ros2, '/robot1/planner', 'strategy')
        deadline = time.monotonic() + 60
        while '/robot1/planner' not in ros2.daemon_nodes() and time.monotonic() < deadline:
            time.sleep(0.5)
    finally:
        code = ros2.interrupt(planner)
    assert_clean_exit(planner, code, README_PLANNER_RUN)
    # The stopped node leaves the graph of a peer that stays (the daemon), and so does every
    # hidden node of its process: its DDS participant went with its last node
    # (runtime.teardown), so nothing of it is left for the peers to write to.
    stopped = time.monotonic()
    while '/robot1/planner' in ros2.daemon_nodes() and time.monotonic() < stopped + 60:
        time.sleep(0.5)
    every = ros2.daemon_nodes('--all')
    assert not [name for name in every if name.startswith('/robot1/')], every


# -- one launched team, several checks ------------------------------------------------------

class Team:
    """The README's sim_team launch line, running for the checks below."""

    def __init__(self, ros2):
        self.ros2 = ros2
        self.proc = ros2.start(*bash(README_TEAM_LAUNCH), name='sim_team')
        self.joined = None
        self.code = None
        self.joined_code = None

    def stop(self) -> None:
        """Ctrl-C to the team's launch and the joined robot's at once."""
        running = {}
        if self.joined is not None and self.joined_code is None:
            running['joined'] = self.joined
        if self.code is None:
            running['team'] = self.proc
        codes = self.ros2.interrupt_all(running)
        self.joined_code = codes.get('joined', self.joined_code)
        self.code = codes.get('team', self.code)


def team_test(test):
    """
    Mark a test of the launched team: on both RMWs, and with the others on one worker.

    They share the team (pytest-xdist --dist loadgroup keeps a group on one worker, in this
    order, the last one stopping it).
    """
    return pytest.mark.both_rmws(pytest.mark.xdist_group('test_ros2_cli_team')(test))


@pytest.fixture(scope='module')
def team(ros2):
    """Launch two robots, three targets; yield once they plan; stop at the end."""
    team = Team(ros2)
    try:
        team.proc.wait_for(r'\[robot2\.planner\]: goal \(', timeout=150)
        team.proc.wait_for(r'\[robot1\.planner\]: goal \(', timeout=60)
        yield team
    finally:
        team.stop()


@team_test
def test_team_follows_the_launch_arguments(team):
    out = team.proc.output
    assert re.search(r"sim_world: 2 robots \['robot1', 'robot2'\], 3 targets .*clock on", out), \
        out[-4000:]
    assert 'robot3' not in out
    assert out.count('process started') == 9
    # each localizer starts from the IMU's heading (the robots start facing north), not yaw 0
    yaws = re.findall(r'\[robot\d\.localizer\]: filter started at .* yaw (-?[\d.]+) rad', out)
    assert len(yaws) == 2 and all(abs(float(y) - math.pi / 2) < 0.2 for y in yaws), yaws


@team_test
def test_team_topics_reach_a_default_qos_subscriber(team):
    """`ros2 topic echo` with the default QoS gets a message on every published topic."""
    ros2 = team.ros2
    expected = {'/clock', '/tf', '/tf_static', '/sim/targets', '/sim/robots', '/sim/markers',
                '/sim/observation', '/sim/observed_count'}
    for robot in ('robot1', 'robot2'):
        expected |= {f'/{robot}/{t}' for t in (
            'gps/fix', 'imu/data', 'odom', 'scan', 'detections', 'sim/ground_truth',
            'odometry/filtered', 'team/pose', 'team/targets', 'goal_pose', 'planner/urgency',
            'planner/utility', 'cmd_vel', 'navigator/status')}
    deadline = time.monotonic() + 90.0
    while True:  # one listing can miss a publisher on a loaded machine: list again
        listing = ros2.run('ros2', 'topic', 'list', '-v', '--no-daemon', '--spin-time',
                           '3').stdout
        published = listing.split('Subscribed topics:')[0]
        topics = dict(re.findall(r'\* (\S+) \[(\S+)\] \d+ publisher', published))
        if expected <= set(topics) or time.monotonic() > deadline:
            break
    assert expected <= set(topics), sorted(expected - set(topics))
    # latched topics (transient local) publish on change: a late volatile subscriber gets
    # their history only by asking for it; /parameter_events only on a change
    latched = re.compile(r'/tf_static$|navigator/status$|planner/(urgency|utility)$|/map$')
    skip = {'/parameter_events'}
    commands, names = [], []
    for topic, kind in sorted(topics.items()):
        if topic in skip or topic.startswith('/robot2/'):  # robot2's are robot1's twins
            continue
        qos = (['--qos-reliability', 'reliable', '--qos-durability', 'transient_local']
               if latched.search(topic) else DEFAULT_QOS)
        commands.append(['ros2', 'topic', 'echo', '--once', '--timeout', '40', '--no-arr',
                         '--no-str', *qos, topic, kind])
        names.append(topic)
    results = run_parallel(ros2, commands, timeout=120)
    silent = [(names[i], out[-300:]) for i, (_, out) in enumerate(results) if '---' not in out]
    assert not silent, silent


def _echo_transforms(ros2, topic: str, wanted: set, qos: list,
                     timeout: float = 60.0) -> tuple[set, str]:
    """Echo topic until every wanted (parent, child) pair came or timeout: (pairs, output)."""
    proc = ros2.start('ros2', 'topic', 'echo', *qos, topic, 'tf2_msgs/msg/TFMessage',
                      name=f'echo {topic}')

    def pairs() -> set:
        found = re.findall(r'frame_id: (\S+)\n\s+child_frame_id: (\S+)', proc.output)
        return {(parent.strip("'"), child.strip("'")) for parent, child in found}

    deadline = time.monotonic() + timeout   # the echo's own start-up counts in it
    while not wanted <= pairs() and time.monotonic() < deadline and proc.alive():
        time.sleep(0.2)
    ros2.interrupt(proc)
    return pairs(), proc.output[-2000:]


@team_test
def test_team_tf_tree(team):
    """REP 105 per robot: map -> robotN/odom -> robotN/base_link, laser mount static."""
    ros2 = team.ros2
    robots = ('robot1', 'robot2')
    dynamic, dynamic_out = _echo_transforms(ros2, '/tf', {pair for r in robots for pair in (
        ('map', f'{r}/odom'), (f'{r}/odom', f'{r}/base_link'))}, [])
    # /tf_static is latched (sent once, transient local): say so, as tf2's listeners do; the
    # echo's own QoS choice follows the publishers it has discovered when it starts
    static, static_out = _echo_transforms(ros2, '/tf_static', {
        (f'{r}/base_link', f'{r}/laser') for r in robots},
        ['--qos-reliability', 'reliable', '--qos-durability', 'transient_local'])
    for robot in robots:
        assert ('map', f'{robot}/odom') in dynamic, (dynamic, dynamic_out)
        assert (f'{robot}/odom', f'{robot}/base_link') in dynamic, (dynamic, dynamic_out)
        assert (f'{robot}/base_link', f'{robot}/laser') in static, (static, static_out)
    scan = ros2.run('ros2', 'topic', 'echo', '--once', '--no-arr', '/robot1/scan',
                    'sensor_msgs/msg/LaserScan', timeout=60).stdout
    assert 'frame_id: robot1/laser' in scan, scan


@team_test
def test_team_record_line_from_readme(team):
    """Run the README's record line on the running team: a bag with the offered QoS in it."""
    ros2 = team.ros2
    proc = ros2.start(*bash(README_RECORD), name='record')
    try:
        proc.wait_for(r'recording .*goal_pose', timeout=60)
        time.sleep(3.0)
    finally:
        code = ros2.interrupt(proc)
    assert_clean_exit(proc, code, README_RECORD)
    metadata = open(os.path.join(ros2.home, 'team_bag', 'metadata.yaml'), encoding='utf-8').read()
    assert re.search(r'offered_qos_profiles:\s*\n\s*- ', metadata) and \
        'reliability: reliable' in metadata, metadata[:3000]
    shutil.rmtree(os.path.join(ros2.home, 'team_bag'))
    for _ in range(3):  # the CLI's new daemon may not have discovered the topic yet
        echo = ros2.run(*bash(README_GOAL_ECHO.replace('echo', 'echo --once')), timeout=60)
        if 'does not appear to be published yet' not in echo.stdout:
            break
        time.sleep(2.0)
    assert 'frame_id: map' in echo.stdout, echo.stdout
    described = ros2.run(*bash(README_DESCRIBE), timeout=60).stdout
    assert re.search(r'Min value: .*\n.*Max value: ', described), described


@team_test
def test_teammate_joins_the_launched_team(team):
    """
    robot.launch.py for robot3 plus a /sim/spawn: both sides see each other, it plans.

    Its params file sets the strategy and no strategy argument is given: the file's holds.
    """
    ros2 = team.ros2
    params = os.path.join(ros2.home, 'robot3.yaml')
    with open(params, 'w', encoding='utf-8') as handle:
        handle.write('/**/planner:\n  ros__parameters:\n    strategy: cog_following\n')
    team.joined = ros2.start('ros2', 'launch', 'region_tracking', 'robot.launch.py',
                             'namespace:=robot3', 'with_driver:=false', 'use_sim_time:=true',
                             f'params_file:={params}', name='robot3')
    ros2.run('ros2', 'topic', 'pub', '--once', '-w', '1', '/sim/spawn', 'std_msgs/msg/String',
             '{data: robot3}', timeout=60)
    team.joined.wait_for(r'\[robot3\.planner\]: goal \(', timeout=150)
    team.proc.wait_for(r'\[robot1\.planner\]: discovered teammate /robot3', timeout=60)
    team.joined.wait_for(r'\[robot3\.planner\]: discovered teammate /robot1', timeout=60)
    joined, first = param_round(ros2, [('get', '/robot3/planner', 'strategy'),
                                       ('get', '/robot1/planner', 'strategy')])
    assert 'value is: cog_following' in joined, joined
    assert 'value is: global_max' in first, first
    for out in (team.proc.output, team.joined.output):
        itself = re.search(r'\[(robot\d)\.planner\]: discovered teammate /\1\b', out)
        assert not itself, itself.group(0)


@team_test
def test_ctrl_c_stops_every_node_cleanly(team):
    team.stop()
    if team.joined is not None:
        assert_clean_exit(team.joined, team.joined_code, 'ros2 launch robot.launch.py robot3')
        assert team.joined.output.count('process has finished cleanly') == 4
    assert_clean_exit(team.proc, team.code, README_TEAM_LAUNCH)
    assert team.proc.output.count('process has finished cleanly') == 9, team.proc.output[-6000:]


# -- README ---------------------------------------------------------------------------------

def readme_ros2_lines() -> list:
    """Return the `ros2 ...` command lines of README.md's code blocks (continuations joined)."""
    text = open(os.path.join(ROOT, 'README.md'), encoding='utf-8').read()
    text = re.sub(r'\\\n\s*', '', text)
    lines = []
    for line in text.splitlines():
        line = line.strip()
        if line.startswith('ros2 '):
            lines.append(re.sub(r'\s+#.*$', '', line).strip())
    return lines


def test_readme_shows_the_lines_these_tests_run():
    assert sorted(readme_ros2_lines()) == sorted(README_LINES)
    for line in README_LINES:
        shlex.split(line)


# -- without the tools -----------------------------------------------------------------------

def test_without_tf2_msgs_a_process_says_so_once(ros_env):
    """A venv from PyPI alone has no tf2_msgs: each process runs without TF, says so once."""
    try:
        import tf2_msgs  # noqa: F401
        pytest.skip('tf2_msgs is importable in this interpreter')
    except ImportError:
        pass
    robot = ros_env.start_module('region_tracking.nodes.robot', '--with-driver', '--ros-args',
                                 '-r', '__ns:=/r9', '-p', 'port:=/nonexistent/tty')
    robot.wait_for(r'planner of /r9', timeout=90)
    robot.wait_for(r'RMP not reachable', timeout=90)
    time.sleep(1.0)
    # two processes: the robot's (its localizer says it) and the driver's own
    said = re.findall(r'\[r9\.(\w+)\]: tf2_msgs cannot be imported', robot.output)
    assert sorted(said) == ['localizer', 'rmp_driver'], robot.output[-3000:]
    assert robot.stop() == 0 and 'Traceback' not in robot.output, robot.output[-3000:]


def test_on_sim_time_without_clock_a_node_says_so(ros_env):
    planner = ros_env.start_module('region_tracking.nodes.planner_node', '--ros-args', '-r',
                                   '__ns:=/r8', '-p', 'use_sim_time:=true')
    planner.wait_for(r'use_sim_time is true but no /clock message came in \d+ s', timeout=60)
    assert planner.stop() == 0 and 'Traceback' not in planner.output, planner.output[-3000:]


@pytest.mark.both_rmws
def test_repeated_ctrl_c_during_clean_up_still_exits_0(ros_env):
    """Ctrl-C in a terminal plus launch's own SIGINT: more SIGINTs while the node cleans up."""
    planner = ros_env.start_module('region_tracking.nodes.planner_node', '--ros-args', '-r',
                                   '__ns:=/r7')
    planner.wait_for(r'planner of /r7', timeout=60)
    for _ in range(40):
        if not planner.alive():
            break
        planner.popen.send_signal(signal.SIGINT)
        time.sleep(0.01)
    code = planner.wait_exit(timeout=30)
    assert code == 0 and 'Traceback' not in planner.output, (code, planner.output[-3000:])
