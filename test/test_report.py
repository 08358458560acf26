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
`report` on a bag written synthetically with rosbags: the series it reads and the page it draws.

The bag holds two robots driving known paths, their goals, reported targets and urgency
grids, plus the sim's true targets and Observation; a NaN goal and a garbled record are in it
too and must be dropped, not drawn and not fatal.
"""

import math
import os
import subprocess
import sys

import matplotlib.image
import numpy as np
import pytest
from region_tracking.tools.report import load_run, main, make_report
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STORE = get_typestore(Stores.ROS2_JAZZY)
T = STORE.types
SECOND = 1_000_000_000
START = 1_700_000_000 * SECOND


def header(t_ns, frame='map'):
    """Build a std_msgs/Header."""
    stamp = T['builtin_interfaces/msg/Time'](sec=t_ns // SECOND, nanosec=t_ns % SECOND)
    return T['std_msgs/msg/Header'](stamp=stamp, frame_id=frame)


def pose(x, y):
    """Build a geometry_msgs/Pose at (x, y), yaw 0."""
    return T['geometry_msgs/msg/Pose'](
        position=T['geometry_msgs/msg/Point'](x=float(x), y=float(y), z=0.0),
        orientation=T['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0))


def pose_array(t_ns, points):
    """Build a geometry_msgs/PoseArray in map."""
    return T['geometry_msgs/msg/PoseArray'](header=header(t_ns),
                                            poses=[pose(x, y) for x, y in points])


def team_pose(t_ns, x, y):
    """Build the team/pose message of a robot at (x, y)."""
    return T['geometry_msgs/msg/PoseWithCovarianceStamped'](
        header=header(t_ns), pose=T['geometry_msgs/msg/PoseWithCovariance'](
            pose=pose(x, y), covariance=np.eye(6).reshape(-1) * 0.1))


def urgency(t_ns, hot_x, hot_y):
    """Build a 20x20 1 m urgency grid over [0, 20]^2 with a hot spot at (hot_x, hot_y)."""
    ys, xs = np.mgrid[0:20, 0:20] + 0.5
    values = 100.0 * np.exp(-((xs - hot_x) ** 2 + (ys - hot_y) ** 2) / 8.0)
    values = values.astype(np.int8)
    values[0, 0] = -1
    info = T['nav_msgs/msg/MapMetaData'](
        map_load_time=header(t_ns).stamp, resolution=1.0, width=20, height=20,
        origin=pose(0.0, 0.0))
    return T['nav_msgs/msg/OccupancyGrid'](header=header(t_ns), info=info,
                                           data=values.reshape(-1))


def write_bag(path, seconds=20):
    """Write the synthetic two-robot run at 2 Hz; return what was written per topic."""
    topics = {
        '/robot1/team/pose': 'geometry_msgs/msg/PoseWithCovarianceStamped',
        '/robot2/team/pose': 'geometry_msgs/msg/PoseWithCovarianceStamped',
        '/robot1/goal_pose': 'geometry_msgs/msg/PoseStamped',
        '/robot2/goal_pose': 'geometry_msgs/msg/PoseStamped',
        '/robot1/team/targets': 'geometry_msgs/msg/PoseArray',
        '/robot2/team/targets': 'geometry_msgs/msg/PoseArray',
        '/robot1/planner/urgency': 'nav_msgs/msg/OccupancyGrid',
        '/robot2/planner/urgency': 'nav_msgs/msg/OccupancyGrid',
        '/sim/targets': 'geometry_msgs/msg/PoseArray',
        '/sim/observation': 'std_msgs/msg/Float64',
        '/robot1/cmd_vel': 'geometry_msgs/msg/Twist',
    }
    written = dict.fromkeys(topics, 0)
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conns = {t: writer.add_connection(t, ty, typestore=STORE) for t, ty in topics.items()}

        def put(topic, t_ns, msg):
            writer.write(conns[topic], t_ns, STORE.serialize_cdr(msg, topics[topic]))
            written[topic] += 1

        for k in range(2 * seconds):
            t = START + k * SECOND // 2
            s = k / 2.0
            r1 = (2.0 + 0.4 * s, 2.0 + 0.3 * s)    # robot1 drives north-east
            r2 = (18.0 - 0.3 * s, 10.0)             # robot2 drives west
            targets = [(5 + 3 * math.cos(0.1 * s + j), 12 + 3 * math.sin(0.1 * s + j))
                       for j in range(6)]
            put('/robot1/team/pose', t, team_pose(t, *r1))
            put('/robot2/team/pose', t, team_pose(t, *r2))
            put('/sim/targets', t, pose_array(t, targets))
            put('/robot1/team/targets', t, pose_array(t, targets[:2]))
            put('/robot2/team/targets', t, pose_array(t, targets[3:4] if k % 4 else []))
            put('/sim/observation', t, T['std_msgs/msg/Float64'](data=min(75.0, 5.0 * s)))
            put('/robot1/cmd_vel', t, T['geometry_msgs/msg/Twist'](
                linear=T['geometry_msgs/msg/Vector3'](x=0.5, y=0.0, z=0.0),
                angular=T['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.1)))
            if k % 2 == 0:
                for name, hot in (('robot1', (5.0, 12.0)), ('robot2', (14.0, 4.0 + s / 4))):
                    put(f'/{name}/planner/urgency', t, urgency(t, *hot))
                    goal = T['geometry_msgs/msg/PoseStamped'](header=header(t), pose=pose(*hot))
                    put(f'/{name}/goal_pose', t, goal)
        t = START + seconds * SECOND
        bad = T['geometry_msgs/msg/PoseStamped'](header=header(t), pose=pose(math.nan, 1.0))
        put('/robot1/goal_pose', t, bad)
        writer.write(conns['/robot2/goal_pose'], t, b'\x00\x01garbage')
        written['/robot2/goal_pose'] += 1
    return written


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    """Return (path, written counts) of the synthetic bag."""
    path = str(tmp_path_factory.mktemp('report') / 'bag')
    return path, write_bag(path)


def test_load_run_reads_every_series(bag):
    path, written = bag
    run = load_run(path)
    assert run.counts == written
    assert sorted(run.robots) == ['robot1', 'robot2']
    r1 = run.robots['robot1']
    assert r1.path.shape == (40, 3)
    assert r1.path[0, 1:].tolist() == [2.0, 2.0]
    assert r1.path[-1, 1:] == pytest.approx([2.0 + 0.4 * 19.5, 2.0 + 0.3 * 19.5])
    assert r1.path[-1, 0] == pytest.approx(19.5)
    assert len(r1.goal) == 20                        # the NaN goal is dropped
    assert len(run.robots['robot2'].goal) == 20      # the garbled record is skipped
    assert len(r1.urgency) == 20 and r1.urgency[0].values.shape == (20, 20)
    assert math.isnan(r1.urgency[0].values[0, 0])    # -1 = unknown
    assert r1.urgency[0].extent == (0.0, 20.0, 0.0, 20.0)
    assert len(run.truth_targets) == 40 and run.truth_targets[0][1].shape == (6, 2)
    assert run.observation[-1][1] == 75.0
    assert run.ignored == ['/robot1/cmd_vel']
    assert r1.position_at(-1.0) is None
    assert r1.position_at(1.2) == pytest.approx((2.4, 2.3))
    assert r1.goal_at(3.0) == (5.0, 12.0)


def png_is_drawing(path, min_colours=20):
    """Return True when path is a PNG with real content (many colours, not blank)."""
    image = matplotlib.image.imread(path)
    colours = np.unique(image.reshape(-1, image.shape[-1]), axis=0)
    return image.shape[0] > 200 and image.shape[1] > 200 and len(colours) >= min_colours


def test_make_report_draws_page(bag, tmp_path):
    path, _ = bag
    out = str(tmp_path / 'out')
    page, run = make_report(path, out, snapshots=3)
    assert page == os.path.join(out, 'index.html')
    pngs = sorted(f for f in os.listdir(out) if f.endswith('.png'))
    assert pngs == ['observation.png', 'trajectories.png', 'urgency_00.png', 'urgency_01.png',
                    'urgency_02.png']
    for png in pngs:
        assert os.path.getsize(os.path.join(out, png)) > 10_000, png
        assert png_is_drawing(os.path.join(out, png)), png
    text = open(page, encoding='utf-8').read()
    for png in pngs:
        assert f'src="{png}"' in text
    assert '75.0 %' in text
    assert 'robot1, robot2' in text
    assert '/robot1/cmd_vel' in text          # listed, not drawn
    # The snapshots differ: robot2's hot spot moves north over time.
    first = matplotlib.image.imread(os.path.join(out, 'urgency_00.png'))
    last = matplotlib.image.imread(os.path.join(out, 'urgency_02.png'))
    assert first.shape == last.shape and not np.array_equal(first, last)


def test_report_cli(bag, tmp_path):
    path, _ = bag
    out = str(tmp_path / 'cli')
    result = subprocess.run([sys.executable, '-m', 'region_tracking.tools.report', path,
                             '-o', out, '--snapshots', '1'], capture_output=True, text=True,
                            cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    assert 'final Observation: 75.00 %' in result.stdout
    assert os.path.isfile(os.path.join(out, 'urgency_00.png'))
    assert main([str(tmp_path / 'missing')]) == 2


def test_report_on_empty_bag(tmp_path):
    path = str(tmp_path / 'empty')
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        writer.add_connection('/robot1/team/pose', 'geometry_msgs/msg/PoseWithCovarianceStamped',
                              typestore=STORE)
    page, run = make_report(path, str(tmp_path / 'out'))
    assert run.robots == {} and os.path.isfile(page)
    assert 'not recorded' in open(page, encoding='utf-8').read()
