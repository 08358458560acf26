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
Faults of a running simulated team, over real DDS with every robot its own process.

- A robot's process is killed (SIGKILL, a crash): the others forget it after peer_timeout,
  not before, then plan for a team of two; a robot started mid-run joins: everyone hears it
  and plans for three again, and the newcomer plans and moves.
- A burst of garbage on the team topics (NaN, infinities, wrong frames, out of bounds,
  5000-pose arrays, bytes that are not CDR, a wrong type on a team topic name) crashes nobody
  and the goals stay finite and in bounds.
"""

import json
import math
import os
import re
import time

import numpy as np
import pytest
from region_tracking.tools.processes import remove_orphan_shm
from region_tracking.tools.report import load_run
from region_tracking.tools.sim_team import record_command, robot_command, sim_command

pytestmark = pytest.mark.ros

HERE = os.path.dirname(os.path.abspath(__file__))
TOPIC = 'region_tracking.tools.topic'
PEER_TIMEOUT = 3.0
BOUNDS = (0.0, 0.0, 50.0, 50.0)


def start_team(ros_env, names, rtf=1.0, bag=None):
    """Start the sim world (+ recorder) and one robot process per name; return the robots."""
    if bag:
        ros_env.start(record_command(bag), name='record')
    robots = {n: ros_env.start(robot_command(n, 'global_max',
                                             [f'peer_timeout:={PEER_TIMEOUT}']), name=n)
              for n in names}
    ros_env.start(sim_command(names, 12, 3, rtf), name='sim')
    return robots


def wait_heard(robots, timeout=120.0):
    """Wait until every robot's planner has heard every other robot."""
    for name, proc in robots.items():
        for other in robots:
            if other != name:
                proc.wait_for(f'teammate /{other} heard', timeout=timeout)


def wait_after(proc, first, then, timeout=90.0):
    """Wait for a line matching then that comes after the last line matching first."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        lines = list(proc.lines)
        marks = [i for i, line in enumerate(lines) if re.search(first, line)]
        if marks and any(re.search(then, line) for line in lines[marks[-1] + 1:]):
            return
        time.sleep(0.5)
    raise AssertionError(f'{proc.name}: no {then!r} after {first!r} within {timeout} s:\n'
                         + proc.output[-3000:])


def wait_moved(ros_env, name, distance=1.5, timeout=120.0):
    """Wait until robot name's team/pose is distance m from its first one (net, not noise)."""
    echo = ros_env.start_module(TOPIC, 'echo', f'/{name}/team/pose',
                                'geometry_msgs/msg/PoseWithCovarianceStamped', '--reliable',
                                name=f'{name}_pose')

    def far_enough(msgs):
        xy = [(m['pose']['pose']['position']['x'], m['pose']['pose']['position']['y'])
              for m in msgs]
        return any(math.dist(p, xy[0]) >= distance for p in xy)

    try:
        echo.wait_message(far_enough, timeout)
    finally:
        echo.stop()


def goals_between(run, name, start, end):
    """Return the (K, 2) goals robot name published in sim time [start, end] (bag time)."""
    goals = np.array(run.robots[name].goal, dtype=float).reshape(-1, 3)
    keep = (goals[:, 0] >= start) & (goals[:, 0] <= end)
    return goals[keep, 1:]


def test_killed_robot_is_forgotten_and_new_robot_joins(ros_env, tmp_path):
    bag = str(tmp_path / 'bag')
    robots = start_team(ros_env, ['robot1', 'robot2', 'robot3'], bag=bag)
    wait_heard(robots)
    # The recorder finds topics once a second: let it record robot2 before robot2 dies.
    recorder = ros_env.processes[0]
    for suffix in ('team/pose', 'goal_pose'):
        recorder.wait_for(f'recording /robot2/{suffix}', timeout=60)
    wait_after(robots['robot2'], 'teammate /robot3 heard', r'goal \(')
    time.sleep(3.0)
    for proc in (robots['robot1'], robots['robot3']):
        assert 'forgot /robot2' not in proc.output, proc.output[-3000:]

    # robot2 crashes.
    victim = robots.pop('robot2')
    victim.popen.kill()
    victim.popen.wait(timeout=30)
    # Its Fast DDS shared memory is removed at the end: unlinking files while the others run
    # races with their use of the shared ports and can cut a newcomer off from them.
    for proc in robots.values():
        proc.wait_for(r'forgot /robot2: silent for more than', timeout=60)
    # ... and plan for the team that is left: itself and one teammate.
    for proc in robots.values():
        wait_after(proc, r'forgot /robot2', r'goal \(.*; 2 robot\(s\)')

    # robot4 joins: the sim spawns its body, then its process starts.
    spawn = ros_env.start([os.path.join(HERE, 'processes', 'probe_publish.py'), '/sim/spawn',
                           'std_msgs/msg/String', json.dumps({'data': 'robot4 25.0 40.0 0.0'}),
                           '1'], name='spawn')
    assert spawn.wait_exit(timeout=60) == 0, spawn.output
    sim = next(p for p in ros_env.processes if p.name == 'sim')
    sim.wait_for(r'spawned robot robot4', timeout=30)
    robots['robot4'] = ros_env.start(robot_command('robot4', 'global_max',
                                                   [f'peer_timeout:={PEER_TIMEOUT}']),
                                     name='robot4')
    robots['robot4'].wait_for(r'goal \(', timeout=90)
    wait_heard(robots)
    for proc in robots.values():
        wait_after(proc, r'teammate /robot(1|3|4) heard', r'goal \(.*; 3 robot\(s\)')
    # Let the three of them plan for a while, then stop everyone (the recorder first).
    echo = ros_env.start_module(TOPIC, 'echo', '/robot4/goal_pose',
                                'geometry_msgs/msg/PoseStamped', '--count', '10', '--reliable')
    assert echo.wait_exit(timeout=120) == 0, echo.output
    # ... and until robot4 has driven (on a loaded machine ten goals can come before that)
    wait_moved(ros_env, 'robot4')
    for proc in robots.values():
        assert proc.alive(), proc.output[-3000:]
    ros_env.processes[0].stop()
    ros_env.stop_all()
    remove_orphan_shm()
    for proc in robots.values():
        assert proc.popen.returncode == 0, proc.output[-3000:]
        assert 'Traceback' not in proc.output, proc.output[-3000:]

    run = load_run(bag)
    kill_time = run.robots['robot2'].path[-1, 0]      # its last team/pose
    after = kill_time + PEER_TIMEOUT + 1.0
    end = run.duration
    survivors = {n: goals_between(run, n, after, end) for n in ('robot1', 'robot3')}
    for name, goals in survivors.items():
        assert len(goals) >= 3, f'{name} stopped planning after robot2 died'
        assert np.isfinite(goals).all()
    # robot4 is in the team: it planned and moved.
    path4 = run.robots['robot4'].path
    assert len(path4) > 5
    assert float(np.sum(np.hypot(*np.diff(path4[:, 1:], axis=0).T))) > 1.0, 'robot4 never moved'
    assert len(run.robots['robot4'].goal) >= 5


def test_garbage_on_team_topics_crashes_nobody(ros_env):
    robots = start_team(ros_env, ['robot1', 'robot2'])
    wait_heard(robots)
    garbage = ros_env.start([os.path.join(HERE, 'processes', 'probe_garbage.py'), 'robot1',
                             '--seconds', '5'], name='garbage')
    assert garbage.wait_exit(timeout=120) == 0, garbage.output
    assert 'garbage sent' in garbage.output
    for name, proc in robots.items():
        echo = ros_env.start_module(TOPIC, 'echo', f'/{name}/goal_pose',
                                    'geometry_msgs/msg/PoseStamped', '--count', '4',
                                    '--reliable')
        assert echo.wait_exit(timeout=120) == 0, echo.output + proc.output[-3000:]
        for line in echo.lines:
            if line.startswith('{'):
                p = json.loads(line)['pose']['position']
                assert math.isfinite(p['x']) and math.isfinite(p['y'])
                assert BOUNDS[0] <= p['x'] <= BOUNDS[2] and BOUNDS[1] <= p['y'] <= BOUNDS[3]
    for name, proc in robots.items():
        assert proc.alive(), proc.output[-3000:]
        assert 'Traceback' not in proc.output, proc.output[-3000:]
    # The garbage did reach the planner of robot2 and was dropped there, with a warning.
    assert 'dropped' in robots['robot2'].output, robots['robot2'].output[-3000:]
    ros_env.stop_all()
    for proc in robots.values():
        assert proc.popen.returncode == 0, proc.output[-3000:]
